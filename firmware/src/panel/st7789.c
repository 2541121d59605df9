/* SPDX-License-Identifier: MIT */
/* firmware/panel: ST7789 (Sitronix), 240x320 GRAM, 18-bit. The register values are the
 * vendor's reference init (porch, gate, VCOM, power, gamma); untested on hardware here. */
#include "qshade/config.h"
#include "qshade/panel.h"

#if QS_CFG_PANEL_ST7789
/* cmd, n params, delay ms, params */
static const uint8_t st7789_init[] = {
    0xB2, 5, 0, 0x0C, 0x0C, 0x00, 0x33, 0x33, /* PORCTRL: porches */
    0xB7, 1, 0, 0x35,                         /* GCTRL: VGH 13.26 V, VGL -10.43 V */
    0xBB, 1, 0, 0x19,                         /* VCOMS 0.725 V */
    0xC0, 1, 0, 0x2C,                         /* LCMCTRL */
    0xC2, 2, 0, 0x01, 0xFF,                   /* VDVVRHEN: VDV/VRH from the registers */
    0xC3, 1, 0, 0x12,                         /* VRHS */
    0xC4, 1, 0, 0x20,                         /* VDVS */
    0xC6, 1, 0, 0x0F,                         /* FRCTRL2: 60 Hz */
    0xD0, 2, 0, 0xA4, 0xA1,                   /* PWCTRL1: AVDD 6.8 V, AVCL -4.8 V, VDS 2.3 V */
    0xE0, 14, 0, 0xD0, 0x04, 0x0D, 0x11, 0x13, 0x2B, 0x3F, 0x54, 0x4C, 0x18, 0x0D, 0x0B, 0x1F, 0x23,
    0xE1, 14, 0, 0xD0, 0x04, 0x0C, 0x11, 0x13, 0x2C, 0x3F, 0x44, 0x51, 0x2F, 0x1F, 0x1F, 0x20, 0x23,
    QS_DCS_SLPOUT, 0, QS_PANEL_SLEEP_WAIT_MS,
};

const qs_panel_driver qs_panel_st7789 = {
    "st7789", &qs_panel_dcs_api, 240, 320, st7789_init, (uint16_t)sizeof st7789_init, 20,
};
#endif
