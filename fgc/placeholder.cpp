// Placeholder until the module lands.
namespace fgc { int fgc_placeholder_symbol = 0; }
