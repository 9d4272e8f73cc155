/* Sections of the Cortex-M7 firmware, shared by the board linker scripts (mps2_an500.ld,
   stm32h743.ld), which define the regions REGION_TEXT (flash), REGION_DATA (.data, .bss,
   heap) and REGION_STACK, and the sizes kept for the heap and the main stack. */
ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : ALIGN(128)
  {
    KEEP(*(.isr_vector))
  } > REGION_TEXT

  .text :
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    __fini_array_start = .;
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array))
    __fini_array_end = .;
    . = ALIGN(8);
  } > REGION_TEXT

  /* Unwind tables: none are needed without exceptions, but libgcc's objects carry some. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > REGION_TEXT
  .ARM.exidx :
  {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > REGION_TEXT

  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(8);
    __data_end = .;
  } > REGION_DATA AT > REGION_TEXT
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start = .;
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
    __bss_end__ = .;
  } > REGION_DATA

  /* newlib's stdio buffers (outside the cycle, which never allocates). */
  .heap (NOLOAD) : ALIGN(8)
  {
    __heap_start = .;
    end = .;
    . += __heap_size;
    __heap_end = .;
  } > REGION_DATA

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_bottom = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > REGION_STACK

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}
