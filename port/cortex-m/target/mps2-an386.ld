/* Linker script for QEMU's mps2-an386 (Arm MPS2 FPGA board, AN386 image: Cortex-M4).
 * Memory map as QEMU 7.2 models it (`info mtree -f` in the QEMU monitor, see docs/target.md):
 *   0x00000000  4 MiB  ZBT SSRAM1  -> used as FLASH here (code, const data, .data load image)
 *   0x20000000  4 MiB  ZBT SSRAM2/3 -> RAM (.data, .bss, stack)
 * On a real MCU only the two region lengths change; keep FLASH read-only in spirit: nothing in
 * the image writes to it. Sizes are deliberately the real part's, not QEMU's, when porting. */
ENTRY(rattle_reset_handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Main stack at the top of RAM. RATTLE_STACK_SIZE is reserved and checked at link time. */
RATTLE_STACK_SIZE = DEFINED(RATTLE_STACK_SIZE) ? RATTLE_STACK_SIZE : 0x4000;

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
    KEEP(*(.init)) KEEP(*(.fini))
  } > FLASH

  .rodata : ALIGN(4)
  {
    *(.rodata .rodata.*)
  } > FLASH

  .ARM.exidx : ALIGN(4)
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  /* Stack: the linker fails if .bss and the reserved stack do not fit. */
  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit__ = .;
    . = . + RATTLE_STACK_SIZE;
    . = ALIGN(8);
    __stack_top__ = .;
  } > RAM

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
