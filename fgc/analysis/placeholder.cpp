// Placeholder until the module lands.
namespace fgc::analysis { int placeholder_symbol = 0; }
