// Reset handler and vector table for the bare-metal Cortex-M7 image: enable the FPU, copy .data, zero .bss, run
// static constructors, call main. No newlib start-up code (crt0) is linked, so nothing registers atexit handlers
// or touches the heap before main.
#include <cstddef>
#include <cstdint>

extern "C" {
// Provided by cortex_m7.ld.
extern std::uint32_t _sidata;
extern std::uint32_t _sdata;
extern std::uint32_t _edata;
extern std::uint32_t _sbss;
extern std::uint32_t _ebss;
extern std::uint32_t _estack;
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

int main();
[[noreturn]] void Reset_Handler();
void Default_Handler();
}

namespace {

// Coprocessor access control register: CP10 and CP11 (the FPU) need full access before any FP instruction runs.
volatile std::uint32_t& cpacr() { return *reinterpret_cast<volatile std::uint32_t*>(0xE000ED88u); }

void enable_fpu() {
  cpacr() = cpacr() | (0xFu << 20);
  __asm volatile("dsb\n\tisb" ::: "memory");
}

// Index loops, not memcpy/memset: keeps the start-up code independent of the C library.
void copy_data() {
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata; ++dst, ++src) *dst = *src;
}

void zero_bss() {
  for (std::uint32_t* dst = &_sbss; dst < &_ebss; ++dst) *dst = 0u;
}

void run_constructors() {
  const std::ptrdiff_t n_pre = __preinit_array_end - __preinit_array_start;
  for (std::ptrdiff_t i = 0; i < n_pre; ++i) __preinit_array_start[i]();
  const std::ptrdiff_t n_init = __init_array_end - __init_array_start;
  for (std::ptrdiff_t i = 0; i < n_init; ++i) __init_array_start[i]();
}

}  // namespace

extern "C" [[noreturn]] void Reset_Handler() {
  enable_fpu();
  copy_data();
  zero_bss();
  run_constructors();
  static_cast<void>(main());
  for (;;) __asm volatile("wfi");
}

// Every fault and unexpected interrupt parks the core where a debugger can see it. Weak: an image may report
// faults its own way (the emulated test image prints them over semihosting and stops the emulator).
extern "C" __attribute__((weak)) void Default_Handler() {
  for (;;) __asm volatile("bkpt #0");
}

using Handler = void (*)();

// Cortex-M core vectors (16) followed by the first device interrupts; a real part lists its full IRQ table here.
constexpr std::size_t kCoreVectors = 16;
constexpr std::size_t kDeviceVectors = 16;

__attribute__((section(".isr_vector"), used)) const Handler g_vector_table[kCoreVectors + kDeviceVectors] = {
    reinterpret_cast<Handler>(&_estack),  // initial main stack pointer
    Reset_Handler,
    Default_Handler,  // NMI
    Default_Handler,  // HardFault
    Default_Handler,  // MemManage
    Default_Handler,  // BusFault
    Default_Handler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
    Default_Handler,
};
