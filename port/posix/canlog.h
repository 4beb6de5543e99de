/* rattle_canlog: host-only helpers for the can-utils text formats, so rattle-sim logs replay with
 * canplayer and candump recordings decode with rattle's codec.
 *   candump -L log line:  "(1700000000.123456) vcan0 123#DEADBEEF"
 *   compact frame:        "123#DEADBEEF" (cansend syntax; bytes may be separated by '.')
 * Classic CAN data frames only: remote frames ("123#R") and CAN FD ("123##1...") are reported as
 * RATTLE_ERR_PARSE, more than 8 data bytes as RATTLE_ERR_LENGTH. Extended (8 hex digit) IDs are
 * parsed and flagged. No heap, no global state. */
#ifndef RATTLE_CANLOG_H
#define RATTLE_CANLOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rattle/can.h"
#include "rattle/error.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_CANLOG_IFNAME_MAX 16u /* IFNAMSIZ, including the terminating NUL */
#define RATTLE_CANLOG_LINE_MAX   80u /* longest line rattle_canlog_format writes, incl. NUL */
#define RATTLE_CANLOG_EFF_MASK   0x1FFFFFFFu

/* One candump -L record. */
typedef struct rattle_canlog_rec {
    int64_t sec;                          /* timestamp, seconds (Unix time), >= 0 */
    uint32_t usec;                        /* timestamp, microseconds 0 .. 999999 */
    char iface[RATTLE_CANLOG_IFNAME_MAX]; /* interface name, 1..15 characters */
    bool extended;                        /* 29-bit ID (written with 8 hex digits) */
    rattle_can_frame_t frame;             /* id (11 or 29 bit), len 0..8, data */
} rattle_canlog_rec_t;

/* Parse "ID#DATA" (no surrounding spaces). 3 hex digits: 11-bit ID <= 0x7FF; 8 hex digits:
 * 29-bit ID (*extended = true). DATA: 0..8 bytes of 2 hex digits, optionally '.'-separated.
 * extended may be NULL. Errors: RATTLE_ERR_NULL, RATTLE_ERR_PARSE, RATTLE_ERR_LENGTH. */
rattle_err_t rattle_canlog_parse_frame(const char *text, rattle_can_frame_t *frame, bool *extended);

/* Parse one candump -L line: "(SEC.USEC) IFACE ID#DATA", optionally followed by " R" or " T"
 * (candump -x direction) and a line end ("\n" or "\r\n"). USEC has exactly 6 digits.
 * Errors: RATTLE_ERR_NULL, RATTLE_ERR_PARSE (any syntax error), RATTLE_ERR_LENGTH (> 8 bytes).
 * On error *rec is zeroed. */
rattle_err_t rattle_canlog_parse(const char *line, rattle_canlog_rec_t *rec);

/* Write "ID#DATA" (uppercase hex, 3 or 8 ID digits) into buf. Returns the length written
 * (excluding NUL), or a negative rattle_err_t: RATTLE_ERR_NULL, RATTLE_ERR_LENGTH (len > 8),
 * RATTLE_ERR_ABOVE_MAX (ID too large for its format), RATTLE_ERR_CAPACITY (buf too small). */
int rattle_canlog_format_frame(const rattle_can_frame_t *frame, bool extended, char *buf,
                               size_t size);

/* Write one candump -L line "(SEC.USEC) IFACE ID#DATA\n" into buf (RATTLE_CANLOG_LINE_MAX bytes
 * always suffice). Returns the length (excluding NUL) or a negative rattle_err_t as above, plus
 * RATTLE_ERR_PARSE for an empty or over-long interface name and RATTLE_ERR_ABOVE_MAX for
 * usec > 999999 or sec < 0. */
int rattle_canlog_format(const rattle_canlog_rec_t *rec, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_CANLOG_H */
