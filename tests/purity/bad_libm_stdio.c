/* Purity self-test fixture: references libm and stdio. check-purity.sh must reject it. */
#include <math.h>
#include <stdio.h>

double purity_bad_libm(double x);

double purity_bad_libm(double x)
{
    (void)puts("x");
    return sqrt(x);
}
