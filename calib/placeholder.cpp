// Placeholder until the module lands.
namespace fgc::calib { int placeholder_symbol = 0; }
