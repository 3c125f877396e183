/* qemu's mps2-an386 board (Arm MPS2 with a Cortex-M4F): code and read-only data (the model) in the 4 MB
   of SSRAM1 at 0 that stands in for flash, everything written in SSRAM2 at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 2M
}
ENTRY(reset_handler)
_stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    __init_array_end = .;
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _data_load = LOADADDR(.data);
  .data : ALIGN(8)
  {
    _data_start = .;
    *(.data*)
    . = ALIGN(8);
    _data_end = .;
  } > RAM AT > FLASH
  .bss (NOLOAD) : ALIGN(64)
  {
    _bss_start = .;
    *(.bss*)
    *(COMMON)
    . = ALIGN(8);
    _bss_end = .;
  } > RAM
}
