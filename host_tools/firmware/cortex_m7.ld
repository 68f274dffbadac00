/* Linker script for a typical Cortex-M7 part with a double-precision FPU, laid out like the STM32F767ZI:
 * 2 MiB of flash at 0x08000000 and 512 KiB of contiguous SRAM at 0x20000000 (128 KiB DTCM + 368 KiB SRAM1 +
 * 16 KiB SRAM2). There is no heap: no section reserves one and `end` is not defined, so anything that tries to
 * link newlib's sbrk-based allocator fails to link (and check_image.py would reject it anyway). */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 2048K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 512K
}

/* The main stack grows down from the top of RAM. The reservation (_stack_reserve, pavise_sections.ld) makes the
 * link fail if .data + .bss leave less than that; check_image.py compares it with the largest -fstack-usage frame,
 * and the emulated test image (qemu_an500.ld) measures the whole call chain against it. */
_estack = ORIGIN(RAM) + LENGTH(RAM);
_stack_guard = 0;  /* no painted guard band below the reserve on the product */

INCLUDE pavise_sections.ld
