/* Linker script for QEMU's mps2-an386 (Arm MPS2 FPGA board, AN386 image: Cortex-M4).
 * Memory map as QEMU 7.2 models it (`info mtree -f` in the QEMU monitor, see docs/target.md):
 *   0x00000000  4 MiB  ZBT SSRAM1  -> used as FLASH here (code, const data, .data load image);
 *                      its last 64 KiB are the CALIB region (the calibration image)
 *   0x20000000  4 MiB  ZBT SSRAM2/3 -> RAM (.data, .bss, stack)
 * On a real MCU only the two region lengths change; keep FLASH read-only in spirit: nothing in
 * the image writes to it. Sizes are deliberately the real part's, not QEMU's, when porting. */
ENTRY(rattle_reset_handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M - 64K
  CALIB (r)   : ORIGIN = 0x003F0000, LENGTH = 64K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Main stack at the top of RAM. RATTLE_STACK_SIZE is reserved and checked at link time. */
RATTLE_STACK_SIZE = DEFINED(RATTLE_STACK_SIZE) ? RATTLE_STACK_SIZE : 0x4000;

SECTIONS
{
  /* The calibration image (const rattle_calib_t in section .rattle_calib) at a fixed address,
   * so that a calibration can be flashed without relinking the code: extract it with
   * `arm-none-eabi-objcopy -O binary -j .rattle_calib image.elf calib.bin`. The code verifies
   * it with rattle_calib_verify() (magic, version, CRC-32, consistency) before use. Listed first
   * so that its input sections are matched before the generic .rodata.* pattern. */
  .rattle_calib : ALIGN(8)
  {
    __rattle_calib_start__ = .;
    KEEP(*(.rattle_calib))
    KEEP(*(.rodata.rattle_calib)) /* a hand-written `const rattle_calib_t rattle_calib`, -fdata-sections */
    __rattle_calib_end__ = .;
  } > CALIB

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
