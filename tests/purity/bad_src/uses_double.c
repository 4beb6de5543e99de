/* Purity self-test fixture (never compiled): a lib source using double and <math.h>.
 * The word double in this comment alone must not be flagged; the code below must. */
#include <math.h>

int purity_bad_src(int x)
{
    double d = x;
    return (int)d;
}
