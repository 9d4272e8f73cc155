/* QEMU's mps2-an500 (Cortex-M7): ZBT SSRAM1 (4 MiB at 0, where -kernel loads the image and
   the core boots from) as flash, ZBT SSRAM2/3 (4 MiB at 0x20000000) as RAM. The regions
   are cut to the firmware budgets (512 KiB flash, 256 KiB RAM) so that an image over
   budget fails to link on this board too. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
  STACK (rw)  : ORIGIN = 0x20040000, LENGTH = 32K
}
REGION_ALIAS("REGION_TEXT", FLASH);
REGION_ALIAS("REGION_DATA", RAM);
REGION_ALIAS("REGION_STACK", STACK);
__heap_size = 8K;
__stack_size = 32K;
INCLUDE sections.ld
