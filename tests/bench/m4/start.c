/* SPDX-License-Identifier: Apache-2.0 */
/* Minimal startup for running Thumb-2 code under qemu-arm user mode: the
 * loader sets up the stack, .data and .bss; exit is the Linux EABI syscall. */
int main(void);
void _start(void);

static void sys_exit(int code)
{
    register int r0 __asm__("r0") = code;
    register int r7 __asm__("r7") = 1;
    __asm__ volatile("svc 0" ::"r"(r0), "r"(r7));
    for (;;)
        ;
}

void _start(void)
{
    sys_exit(main());
}
