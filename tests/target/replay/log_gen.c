/* Host program: writes a candump -L log of an idling gearbox through the lib codec, with bus
 * faults injected, for the replay test (the fault-free idle log comes from rattle-sim).
 *
 * usage: log_gen <out.log> <seconds>
 * Signal: omega = 83.78 + 12.57 cos(2 pi 40 t) rad/s at 1 kHz (Table 1 idle, 3rd order of a
 * six-cylinder four-stroke), three samples per PinionSpeed frame every 3 ms; GearboxState every
 * 100 ms (neutral, 70 degC). Faults, each at a fixed time so the log is reproducible: a corrupted
 * CRC, a lost frame, a burst of 5 lost frames, a repeated frame, a frame of an unknown ID, a
 * short frame, missing samples (0xFFFF), a GearboxState outage longer than its timeout, an
 * implausible speed step and a 200 ms PinionSpeed outage. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rattle/codec.h"

/* t_us: microseconds since the start of the log (printed as an absolute candump time) */
static void put(FILE *f, unsigned long t_us, const rattle_can_frame_t *fr)
{
    fprintf(f, "(%lu.%06lu) vcan0 %03X#", 1700000000ul + t_us / 1000000ul, t_us % 1000000ul,
            (unsigned)fr->id);
    for (unsigned i = 0; i < fr->len; i++) {
        fprintf(f, "%02X", fr->data[i]);
    }
    fprintf(f, "\n");
}

static rattle_q16_t q16(double x)
{
    return (rattle_q16_t)lround(x * 65536.0);
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s <out.log> <seconds>\n", argv[0]);
        return 2;
    }
    FILE *f = fopen(argv[1], "w");
    const double seconds = atof(argv[2]);
    if (f == NULL || !(seconds > 0.0)) {
        fprintf(stderr, "%s: cannot write %s or bad duration\n", argv[0], argv[1]);
        return 1;
    }
    const double pi = 3.14159265358979323846;
    const unsigned n_frames = (unsigned)(seconds * 1000.0 / 3.0);
    uint8_t seq = 0;
    uint8_t state_counter = 0;
    unsigned long next_state_ms = 0;
    for (unsigned k = 0; k < n_frames; k++) {
        const unsigned long t = (3ul * k + 2ul) * 1000ul; /* us: sent after its third sample */
        /* GearboxState every 100 ms, except an outage from 4.0 s to 4.7 s (timeout 500 ms) */
        while (next_state_ms * 1000ul <= t) {
            if (next_state_ms < 4000u || next_state_ms >= 4700u) {
                const rattle_msg_gearbox_state_t gs = {.oil_temp = q16(70.0),
                                                       .oil_temp_valid = true,
                                                       .trans_state = RATTLE_CODEC_TRANS_NEUTRAL,
                                                       .clutch_engaged = true,
                                                       .idle = true};
                rattle_can_frame_t fr;
                if (rattle_codec_encode_gearbox_state(&gs, state_counter, &fr, NULL) != RATTLE_OK) {
                    return 1;
                }
                state_counter = (uint8_t)((state_counter + 1u) & 15u);
                put(f, next_state_ms * 1000ul + 500ul, &fr);
            }
            next_state_ms += 100u;
        }
        rattle_msg_pinion_speed_t m = {.seq = seq};
        for (unsigned i = 0; i < 3u; i++) {
            const double ts = (double)(3u * k + i) * 1e-3;
            m.speed[i] = q16(83.78 + 12.57 * cos(2.0 * pi * 40.0 * ts));
        }
        if (k == 1500u) {
            m.speed[1] = RATTLE_SAMPLE_MISSING; /* one missing sample */
        }
        if (k == 2100u) {
            m.speed[2] = m.speed[1] + q16(60.0); /* implausible step (> speed_step_max) */
        }
        rattle_can_frame_t fr;
        if (rattle_codec_encode_pinion_speed(&m, &fr, NULL) != RATTLE_OK) {
            return 1;
        }
        seq = (uint8_t)(seq + 1u);
        const unsigned ms = 3u * k;
        if (ms >= 6000u && ms < 6200u) {
            continue; /* 200 ms PinionSpeed outage (timeout 50 ms) */
        }
        if (k == 400u || (k >= 700u && k < 705u)) {
            continue; /* one lost frame, then a burst of five */
        }
        if (k == 900u) {
            fr.data[0] ^= 0x5Au; /* corrupted CRC */
        }
        put(f, t, &fr);
        if (k == 1100u) {
            put(f, t + 100ul, &fr); /* repeated frame */
        }
        if (k == 1300u) {
            rattle_can_frame_t u = fr;
            u.id = 0x123u; /* not in the contract */
            put(f, t + 200ul, &u);
            u = fr;
            u.len = 6u; /* short frame */
            put(f, t + 300ul, &u);
        }
    }
    return fclose(f) == 0 ? 0 : 1;
}
