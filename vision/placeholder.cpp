// Placeholder until the module lands.
namespace fgc::vision { int placeholder_symbol = 0; }
