/* STM32H743 (Cortex-M7, 480 MHz, DP FPU): 2 MiB flash at 0x08000000 (boot address), AXI
   SRAM (512 KiB at 0x24000000) for .data, .bss and the heap, DTCM (128 KiB at 0x20000000,
   zero wait states, not reachable by DMA) for the main stack. FLASH and the AXI SRAM are
   cut to the firmware budgets (512 KiB flash, 256 KiB RAM). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
  AXI   (rwx) : ORIGIN = 0x24000000, LENGTH = 256K
  DTCM  (rw)  : ORIGIN = 0x20000000, LENGTH = 128K
}
REGION_ALIAS("REGION_TEXT", FLASH);
REGION_ALIAS("REGION_DATA", AXI);
REGION_ALIAS("REGION_STACK", DTCM);
__heap_size = 8K;
__stack_size = 32K;
INCLUDE sections.ld
