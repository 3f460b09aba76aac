/* QEMU's mps2-an386 (Cortex-M4F): 4 MiB of SSRAM at 0 as code memory, 4 MiB at 0x20000000 as data. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM : ORIGIN = 0x20000000, LENGTH = 4M
}
