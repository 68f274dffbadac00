/* Output sections shared by the product image (cortex_m7.ld) and the emulated test image (qemu_an500.ld). The
 * including script defines the FLASH and RAM regions, _estack and _stack_guard [bytes]. */

/* The main stack's reserve, the same for both images (keep --stack-reserve in CMakeLists.txt equal). The whole call
 * chain's high-water mark measured under QEMU is 15.2 KiB (Planner::replan; plan() alone 14.9 KiB): 23 KiB keeps
 * 7.8 KiB spare, and with the product's ~8.6 KiB of static RAM (Planner, Plan, Replan) stays within its 32 KiB. */
_stack_reserve = 23K;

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

  /* The stack reserve, with a guard band below it (qemu_an500.ld: painted, so that a stack that outgrows the
   * reserve is measured instead of silently overwriting .bss). _sstack_guard <= _sstack < _estack_reserve. */
  .stack_reserve (NOLOAD) : ALIGN(8)
  {
    _sstack_guard = .;
    . = . + _stack_guard;
    _sstack = .;
    . = . + _stack_reserve;
    _estack_reserve = .;
  } > RAM

  /* Destructors of static objects never run on a device that never exits. */
  /DISCARD/ : { *(.fini_array*) }

  .ARM.attributes 0 : { *(.ARM.attributes) }
}
