/* The readouts' one wording of a severity flagged uncertain, per reason (rattle/codec.h). */
#include "rattle/codec.h"

static const char *const uncertain_text[4] = {
    RATTLE_CODEC_UNCERTAIN_UNKNOWN_TEXT, RATTLE_CODEC_UNCERTAIN_TEXT,
    RATTLE_CODEC_UNCERTAIN_HARMONICS_TEXT, RATTLE_CODEC_UNCERTAIN_BOTH_TEXT};

static const char *const uncertain_reason[4] = {"unknown", "irregular", "harmonics",
                                                "irregular+harmonics"};

const char *rattle_codec_uncertain_text(uint8_t why)
{
    return uncertain_text[why & (RATTLE_CODEC_WHY_IRREGULAR | RATTLE_CODEC_WHY_HARMONICS)];
}

const char *rattle_codec_uncertain_reason(uint8_t why)
{
    return uncertain_reason[why & (RATTLE_CODEC_WHY_IRREGULAR | RATTLE_CODEC_WHY_HARMONICS)];
}
