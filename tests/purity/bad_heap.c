/* Purity self-test fixture: references the heap. check-purity.sh must reject this object. */
#include <stdlib.h>

void *purity_bad_heap(size_t n);

void *purity_bad_heap(size_t n)
{
    return malloc(n);
}
