/* SPDX-License-Identifier: MIT */
/* Check image: references the whole public API so every firmware object is linked. */
#include "qshade/exec.h"

static uint8_t frame[64 * 48 * 3];

int main(void)
{
    static qs_exec ex;
    if (qs_exec_init(&ex, frame, sizeof frame, 0, 0) != QS_OK) return 1;
    qs_cmd c;
    c.type = QS_CMD_VIEWPORT;
    c.u.viewport.w = 64;
    c.u.viewport.h = 48;
    (void)qs_exec_apply(&ex, &c);
    c.type = QS_CMD_TRI;
    for (int i = 0; i < 3; i++) {
        c.u.tri[i].p.x_q4 = (i == 1 ? 60 : 2) * 16;
        c.u.tri[i].p.y_q4 = (i == 2 ? 40 : 2) * 16;
        c.u.tri[i].rgb[0] = c.u.tri[i].rgb[1] = c.u.tri[i].rgb[2] = (uint8_t)(i * 100);
    }
    (void)qs_exec_apply(&ex, &c);
    return (int)qs_acos_q30(qs_sin_q30(7)) + (int)qs_isqrt64(99) + qs_recip_q16(3) +
           qs_div_q16(1, 3) + qs_mul_q30(1, 2) + qs_mul_q16(3, 4) + (int)qs_isqrt32(5) +
           qs_cos_q30(9) + (int)qs_err_name(QS_OK)[0];
}
