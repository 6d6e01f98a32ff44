// Deliberately breaks the core rules: the image scan with NO_LIBM (the
// linked images) must reject this object, which calls libm's sinf and sqrt.
#include <math.h>
float wave(float x) { return sinf(x); }
double root(double x) { return sqrt(x); }
