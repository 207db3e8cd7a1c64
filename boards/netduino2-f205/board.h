/*
 * The STM32F205 board (QEMU's netduino2) has the Netduino Plus 2's pinout:
 * the same pins, timers and USART, the map of its board.h.
 */
#include "../netduinoplus2-f405/board.h"
