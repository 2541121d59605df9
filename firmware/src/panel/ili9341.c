/* SPDX-License-Identifier: MIT */
/* firmware/panel: ILI9341 (Ilitek), 240x320 GRAM, 18-bit. Power, VCOM, frame rate and gamma
 * registers as in the vendor's reference init (EFh is undocumented, sent by that init);
 * untested on hardware here. */
#include "qshade/config.h"
#include "qshade/panel.h"

#if QS_CFG_PANEL_ILI9341
static const uint8_t ili9341_init[] = {
    0xEF, 3, 0, 0x03, 0x80, 0x02,
    0xCF, 3, 0, 0x00, 0xC1, 0x30,       /* power control B */
    0xED, 4, 0, 0x64, 0x03, 0x12, 0x81, /* power on sequence */
    0xE8, 3, 0, 0x85, 0x00, 0x78,       /* driver timing A */
    0xCB, 5, 0, 0x39, 0x2C, 0x00, 0x34, 0x02, /* power control A */
    0xF7, 1, 0, 0x20,                   /* pump ratio */
    0xEA, 2, 0, 0x00, 0x00,             /* driver timing B */
    0xC0, 1, 0, 0x23,                   /* PWCTR1: GVDD 4.6 V */
    0xC1, 1, 0, 0x10,                   /* PWCTR2 */
    0xC5, 2, 0, 0x3E, 0x28,             /* VMCTR1 */
    0xC7, 1, 0, 0x86,                   /* VMCTR2 */
    0xB1, 2, 0, 0x00, 0x18,             /* FRMCTR1: 79 Hz */
    0xB6, 3, 0, 0x08, 0x82, 0x27,       /* DFUNCTR: 320 lines */
    0xF2, 1, 0, 0x00,                   /* 3-gamma off */
    0x26, 1, 0, 0x01,                   /* GAMSET curve 1 */
    0xE0, 15, 0, 0x0F, 0x31, 0x2B, 0x0C, 0x0E, 0x08, 0x4E, 0xF1, 0x37, 0x07, 0x10, 0x03, 0x0E, 0x09, 0x00,
    0xE1, 15, 0, 0x00, 0x0E, 0x14, 0x03, 0x11, 0x07, 0x31, 0xC1, 0x48, 0x08, 0x0F, 0x0C, 0x31, 0x36, 0x0F,
    QS_DCS_SLPOUT, 0, QS_PANEL_SLEEP_WAIT_MS,
};

const qs_panel_driver qs_panel_ili9341 = {
    "ili9341", &qs_panel_dcs_api, 240, 320, ili9341_init, (uint16_t)sizeof ili9341_init, 20,
};
#endif
