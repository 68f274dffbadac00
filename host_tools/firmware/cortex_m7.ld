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

/* The main stack grows down from the top of RAM. The reservation below makes the link fail if .data + .bss leave
 * less than this; check_image.py compares it with the largest -fstack-usage frame. */
_estack = ORIGIN(RAM) + LENGTH(RAM);
_stack_reserve = 24K;  /* plan_block's frame is ~11.5 KiB, its callees < 2 KiB: 24 KiB + ~6.4 KiB of
                           static RAM (the Plan) keeps stack + static within the 32 KiB budget */

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
  } > FLASH

  /* Unwind tables: with -fno-exceptions they only carry "cannot unwind" markers. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  .preinit_array : ALIGN(4)
  {
    __preinit_array_start = .;
    KEEP(*(.preinit_array*))
    __preinit_array_end = .;
  } > FLASH
  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    __init_array_end = .;
  } > FLASH

  _sidata = LOADADDR(.data);
  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  .stack_reserve (NOLOAD) : ALIGN(8)
  {
    . = . + _stack_reserve;
  } > RAM

  /* Destructors of static objects never run on a device that never exits. */
  /DISCARD/ : { *(.fini_array*) }

  .ARM.attributes 0 : { *(.ARM.attributes) }
}
