/* Linker script of the emulated test image: QEMU's mps2-an500 machine (an MPS2 board with the AN500 FPGA image,
 * Cortex-M7). Memory map as QEMU models it (hw/arm/mps2.c): 4 MiB ZBT SSRAM1 at 0x00000000, from which the core
 * reads its vector table at reset, and 4 MiB ZBT SSRAM2/3 at 0x20000000; both are plain RAM to QEMU, loaded from
 * the ELF. The sections and the stack reserve are the product's (pavise_sections.ld), but the stack starts
 * right at the top of the reserve, above an 8 KiB guard band: the image paints both, so the depth of the whole call
 * chain is measured against the reserve, and a stack that outgrows it is measured too instead of overwriting .bss.
 * The product's flash and RAM budgets are checked on the product image (cortex_m7.ld), not here. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4096K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4096K
}

_stack_guard = 8K;
_estack = _estack_reserve;

INCLUDE pavise_sections.ld
