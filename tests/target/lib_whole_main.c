/* An image that links ALL of lib (--whole-archive, no --gc-sections): the stack analysis reads
 * the libgcc helpers lib needs from its disassembly. Not a test; it only has to link and run. */
int main(void);

int main(void)
{
    return 0;
}
