/* Memory of the Arm MPS2 boards that QEMU emulates as mps2-an386 (Cortex-M4F)
 * and mps2-an500 (Cortex-M7), after QEMU's hw/arm/mps2.c and AN386/AN500:
 *   0x0000_0000 .. 0x003f_ffff  ZBT SSRAM1, 4 MB: code (the boot memory: the
 *                               vector table is read at 0x0)
 *   0x2000_0000 .. 0x203f_ffff  ZBT SSRAM2&3, 4 MB: data
 * FLASH and RAM below are the budget of the microcontroller the firmware
 * must fit (128 KB flash), not the size of the board's SSRAM: the link fails
 * when .text + .rodata + .data outgrow FLASH or .data + .bss outgrow RAM,
 * and the firmware fails at run time (stack painting) when the stack ran
 * into .bss. RAM is the microcontroller's 32 KB budget, which the default
 * simulator meets with room to spare (docs/embedded.md). */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 128K
  RAM   : ORIGIN = 0x20000000, LENGTH = 32K
}
