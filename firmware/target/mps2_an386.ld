/* QEMU mps2-an386 (Cortex-M4F): code memory at 0x0 (ZBT SSRAM1, 4 MiB; the
   image is loaded there by -kernel), data RAM at 0x20000000. RAM is declared
   as 64 KiB, a motor-board-sized part; the stack is not a section: it grows
   down from the top of RAM, and the ASSERT below keeps STACK_RESERVE bytes
   free for it (the loop's computed bound is checked against it at build time
   by tools/stack_bound.py). The Cortex-M3 images (mps2-an385) link with this
   script too: QEMU gives AN385 and AN386 the same memory map (hw/arm/mps2.c;
   `info mtree` on both machines lists the same regions). */
ENTRY(Reset_Handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 64K
}

STACK_RESERVE = 0x2000;
_estack = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > CODE

  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > CODE

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > CODE

  _sidata = LOADADDR(.data);
  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > CODE

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  ASSERT(_ebss + STACK_RESERVE <= _estack, "static RAM leaves no room for the stack")

  /DISCARD/ : { *(.fini_array*) *(.ARM.attributes) }
}
