// Compiled only to give check_no_fma.cmake an object that must fail it (test runtime_fma_check_can_fail).
#include <cmath>

double pavise_fma_probe(double a, double b, double c) { return std::fma(a, b, c); }
