/* Restarts since power-on (reset_count.h). */
#include "reset_count.h"

#include "hal_reset.h"

#define RESET_RECORD_MAGIC 0x52535431u /* "RST1" */

uint32_t reset_count_restart(reset_record *rec, uint32_t flags)
{
    const int valid = rec->magic == RESET_RECORD_MAGIC && rec->check == ~rec->restarts;
    const int power_lost = (flags & (HAL_RESET_POWER_ON | HAL_RESET_BROWN_OUT)) != 0u;
    uint32_t n = 0u;
    if (valid && !power_lost) {
        n = rec->restarts == UINT32_MAX ? UINT32_MAX : rec->restarts + 1u;
    }
    rec->magic = RESET_RECORD_MAGIC;
    rec->restarts = n;
    rec->check = ~n;
    return n;
}
