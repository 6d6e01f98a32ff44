// Deliberately breaks the core rules: the no-heap scan must reject this object.
#include <cstdlib>
void* grab(unsigned n) { return std::malloc(n); }
int* make_int() { return new int(3); }
