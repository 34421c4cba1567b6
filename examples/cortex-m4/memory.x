/* QEMU's mps2-an386 (ARM's AN386 image for the MPS2 board: a Cortex-M4F), as `info mtree` shows
   it: ZBT SSRAM1, 4 MiB at 0x0, holds the code and the vector table; ZBT SSRAM2/3, 4 MiB at
   0x20000000, the data and the stack (which cortex-m-rt puts at the top of RAM, growing down).
   The firmware needs far less: run.sh prints its flash and static RAM from the ELF sections,
   and the firmware its peak stack. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
