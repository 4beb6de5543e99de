/* Purity self-test fixture: float arithmetic, which becomes libgcc soft-float helper calls
 * (__aeabi_fadd, __aeabi_f2iz, ...) on a Cortex-M4 built with -mfloat-abi=soft. */
int purity_bad_float(int a, int b);

int purity_bad_float(int a, int b)
{
    return (int)((float)a * 0.5f + (float)b);
}
