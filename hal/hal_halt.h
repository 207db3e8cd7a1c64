#ifndef HAL_HALT_H
#define HAL_HALT_H

/* Why the firmware stopped; the emulator backend exits with this status. */
enum hal_halt_reason {
    HAL_HALT_DONE = 0,           /* the run ended as planned (replay: end of log) */
    HAL_HALT_INIT = 2,           /* a peripheral failed to initialise */
    HAL_HALT_FAULT = 3,          /* HardFault */
    HAL_HALT_UNEXPECTED_IRQ = 4, /* an interrupt or exception without a handler */
    HAL_HALT_RETURNED = 5,       /* main() returned */
    HAL_HALT_REPLAY_DATA = 6,    /* the replay log could not be read */
};

/* Servo off, interrupts masked, and stop for good. The board loops (the
 * watchdog, if started, resets it); the emulator exits with reason as the
 * status. Context: any, the fault handlers included (I). */
_Noreturn void hal_halt_I(enum hal_halt_reason reason);

#endif
