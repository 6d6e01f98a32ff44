@ FP instructions in an image for the FPU-less Cortex-M3 (what an object
@ built -mfloat-abi=softfp, or inline asm, would bring in; the linker accepts
@ it, the M3 faults on it): the check must name them although no soft-float
@ helper is called.
	.syntax unified
	.cpu cortex-m3
	.thumb
	.text
	.global control_tick
	.type control_tick, %function
control_tick:
	.inst.w 0xee300a01      @ vadd.f32 s0, s0, s2
	.inst.w 0xeef1fa10      @ vmrs APSR_nzcv, fpscr
	bx lr
	.size control_tick, .-control_tick
