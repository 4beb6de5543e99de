/* Purity self-test fixture: integer only, must pass check-purity.sh. */
#include <stdint.h>

int32_t purity_good(int32_t a, int32_t b);

int32_t purity_good(int32_t a, int32_t b)
{
    return (int32_t)(((int64_t)a * b) >> 16);
}
