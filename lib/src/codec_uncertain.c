/* The readouts' one wording of a severity flagged uncertain, per reason (rattle/codec.h). */
#include "rattle/codec.h"

const char *rattle_codec_uncertain_text(uint8_t why)
{
    static const char *const text[4] = {
        RATTLE_CODEC_UNCERTAIN_UNKNOWN_TEXT, RATTLE_CODEC_UNCERTAIN_TEXT,
        RATTLE_CODEC_UNCERTAIN_HARMONICS_TEXT, RATTLE_CODEC_UNCERTAIN_BOTH_TEXT};
    return text[why & (RATTLE_CODEC_WHY_IRREGULAR | RATTLE_CODEC_WHY_HARMONICS)];
}

const char *rattle_codec_uncertain_reason(uint8_t why)
{
    static const char *const reason[4] = {"unknown", "irregular", "harmonics",
                                          "irregular+harmonics"};
    return reason[why & (RATTLE_CODEC_WHY_IRREGULAR | RATTLE_CODEC_WHY_HARMONICS)];
}
