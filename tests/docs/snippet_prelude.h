/* What the porting guide's C examples (docs/porting.md) take from the integrator's own code:
 * the vendor HAL calls, the board's hooks and the timer registers, declared here so that
 * tests/docs/snippets.py can compile every example against the real headers with -Werror. None
 * of it is implemented: the examples are compiled, not linked. */
#ifndef RATTLE_DOCS_SNIPPET_PRELUDE_H
#define RATTLE_DOCS_SNIPPET_PRELUDE_H

#include <stdbool.h>
#include <stdint.h>

#include "can_hal.h"
#include "ecu_app.h"
#include "ecu_edges.h"
#include "edge_hal.h"
#include "rattle/edge.h"
#include "rattle/monitor.h"
#include "rattle/node.h"

/* the vendor's CAN driver */
bool vendor_rx_fifo_read(uint32_t *id, uint8_t *len, uint8_t data[8]);
uint32_t vendor_timer_us(void);
bool vendor_tx_mailbox_put(uint32_t id, uint8_t len, const uint8_t data[8]);
/* the board */
void safe_state(rattle_field_t field, rattle_err_t why);
void count_fault(void);
void enable_can_rx_interrupt(void);
void enable_capture_interrupt(void);
uint32_t board_now_us(void);
/* the sealed calibration in flash and the wheel's configuration */
extern const rattle_calib_t rattle_calib;
extern const rattle_edge_config_t wheel_cfg;
/* an STM32-style general-purpose timer (capture channel 1) */
typedef struct board_tim {
    volatile uint32_t SR;
    volatile uint32_t CNT;
    volatile uint32_t CCR1;
} board_tim_t;
extern board_tim_t *const TIM2;
#define TIM_SR_CC1OF (1u << 9)

#endif /* RATTLE_DOCS_SNIPPET_PRELUDE_H */
