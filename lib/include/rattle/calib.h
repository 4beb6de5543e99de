/* rattle calibration image: a const, CRC-32-protected set of every gear pair's coefficients, the
 * oil and the estimator configuration, built by rattle_calib_build() (the one coefficient path:
 * fixed point, the same on the host and the target), emitted as C by the host tool
 * `rattle-calib` and verified on target before use.
 *
 * The CRC is CRC-32/ISO-HDLC (the zlib/Ethernet CRC: reflected polynomial 0xEDB88320, init and
 * xorout 0xFFFFFFFF; check value of "123456789" = 0xCBF43926) over a defined serialization,
 * never over raw struct memory: every field in declaration order (rattle_calib_t, then for each
 * of the n_pairs pairs every field of rattle_gear_coef_t with its rattle_drag_params_t), each
 * integer little-endian in its declared width; reserved fields and pairs >= n_pairs are not
 * included. rattle_calib_crc() computes it; docs/physics.md lists the byte layout. */
#ifndef RATTLE_CALIB_H
#define RATTLE_CALIB_H

#include <stddef.h>
#include <stdint.h>

#include "rattle/error.h"
#include "rattle/advanced/gear.h"
#include "rattle/advanced/params.h"

#ifdef __cplusplus
extern "C" {
#endif

#define RATTLE_CALIB_MAGIC     0x42494C43u /* "CLIB" little-endian */
#define RATTLE_CALIB_VERSION   2u          /* 2: rattle_gear_coef_t.log2_omega_n added */
#define RATTLE_CALIB_MAX_PAIRS 8u
/* Byte alignment a calibration image's address must have (rattle_calib_verify refuses others with
 * RATTLE_ERR_ALIGN): the alignment of its 64-bit fields on the Cortex-M4 (AAPCS) and x86-64, at
 * least _Alignof(rattle_calib_t) (checked by tests/physics/test_calib.c). */
#define RATTLE_CALIB_ALIGN 8u

/* The calibration image. */
typedef struct rattle_calib {
    uint32_t magic;                                  /* RATTLE_CALIB_MAGIC */
    uint16_t version;                                /* RATTLE_CALIB_VERSION */
    uint8_t n_pairs;                                 /* 1 .. RATTLE_CALIB_MAX_PAIRS */
    uint8_t reserved;                                /* 0 (not covered by the CRC) */
    rattle_est_config_t est;                         /* estimator (engine + sensor) */
    rattle_oil_params_t oil;                         /* oil for the drag model */
    rattle_gear_coef_t pair[RATTLE_CALIB_MAX_PAIRS]; /* coefficients, n_pairs used */
    uint32_t crc;                                    /* rattle_calib_crc() of the above */
} rattle_calib_t;

/* CRC-32/ISO-HDLC of n bytes continuing from crc (start with 0; the function applies init and
 * xorout itself, so crc32(crc32(0, a), b) = crc32(0, a || b)). Bitwise, table-free. */
uint32_t rattle_crc32(uint32_t crc, const uint8_t *data, size_t n);

/* CRC of the calibration's serialization (n_pairs clamped to RATTLE_CALIB_MAX_PAIRS for the
 * computation). calib must not be NULL and must be aligned as rattle_calib_t (below); unlike
 * rattle_calib_verify it does not check (a misaligned image faults on the Cortex-M4). */
uint32_t rattle_calib_crc(const rattle_calib_t *calib);

/* Verify a calibration before use: alignment, magic, version, n_pairs 1 .. 8, CRC, then every
 * pair's fields in range (drag parameters via rattle_drag_check, models in their enums,
 * rms_ref > 0, omega_n > 0). It does not recompute the derived coefficients from the pair's
 * parameters (that is design-time code, not in the ECU's link): the coefficients are what the
 * update uses, and an image edited by hand must be rebuilt by rattle-calib or
 * rattle_calib_build(), not only resealed. Alignment: the image must sit at an address that is a
 * multiple of RATTLE_CALIB_ALIGN (8 on the Cortex-M4 and x86-64: it holds 64-bit fields, which the
 * Cortex-M4 reads with LDRD / LDM, instructions that fault on a misaligned address even where a
 * plain LDR would not); a C object of the type (the image rattle-calib emits) always is, a blob
 * flashed at a raw address must be placed so. Returns RATTLE_OK, RATTLE_ERR_NULL,
 * RATTLE_ERR_ALIGN (misaligned: refused before any read), RATTLE_ERR_VERSION (magic or version),
 * RATTLE_ERR_CAPACITY (n_pairs 0 or > 8, RATTLE_FIELD_PAIR_COUNT), RATTLE_ERR_CRC, or a field
 * error; *diag (may be NULL) names RATTLE_FIELD_CALIBRATION (or the pair's field) and
 * diag->index the pair. */
RATTLE_CHECKRETURN rattle_err_t rattle_calib_verify(const rattle_calib_t *calib,
                                                    rattle_diag_t *diag);

/* Set magic, version and crc of a calibration being built (host tool or on-target init).
 * Returns RATTLE_ERR_NULL or RATTLE_ERR_CAPACITY (n_pairs 0 or > 8), else RATTLE_OK. */
RATTLE_CHECKRETURN rattle_err_t rattle_calib_seal(rattle_calib_t *calib);

/* Build the sealed calibration image of a gearbox from its parameters: est and oil copied,
 * every pair's coefficients by rattle_gear_coef_init(), sealed (rattle_calib_seal) and checked
 * as the target checks it (rattle_calib_verify). The one path from the gearbox description to
 * the coefficients: rattlemon, the ECU image generation and rattle-calib all call it.
 * n_pairs 1 .. RATTLE_CALIB_MAX_PAIRS parameter sets in params[]. Returns RATTLE_OK;
 * RATTLE_ERR_NULL; RATTLE_ERR_CAPACITY (RATTLE_FIELD_PAIR_COUNT); or the first failing field
 * in *diag (may be NULL; diag->index = the pair). On error *out is zeroed (it never verifies). */
RATTLE_CHECKRETURN rattle_err_t rattle_calib_build(const rattle_est_config_t *est,
                                                   const rattle_oil_params_t *oil,
                                                   const rattle_gear_params_t *params,
                                                   uint8_t n_pairs, rattle_calib_t *out,
                                                   rattle_diag_t *diag);

#ifdef __cplusplus
}
#endif

#endif /* RATTLE_CALIB_H */
