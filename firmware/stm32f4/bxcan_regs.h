/* SPDX-License-Identifier: Apache-2.0 */
/* bxCAN registers (RM0090 rev 19, section 32.9), as offsets from CAN1's
 * base, and their bits. Shared by the driver and the register model its
 * tests run against. */
#ifndef FIRMWARE_STM32F4_BXCAN_REGS_H
#define FIRMWARE_STM32F4_BXCAN_REGS_H

#define CAN1_BASE 0x40006400u

#define CAN_MCR       0x000u
#define CAN_MCR_INRQ  (1u << 0)
#define CAN_MCR_SLEEP (1u << 1)
#define CAN_MCR_TXFP  (1u << 2) /* transmit in request order, not by ID */
#define CAN_MCR_RFLM  (1u << 3)
#define CAN_MCR_NART  (1u << 4)
#define CAN_MCR_AWUM  (1u << 5)
#define CAN_MCR_ABOM  (1u << 6) /* leave bus-off by itself after 128 x 11 recessive bits */
#define CAN_MCR_RESET (1u << 15)
#define CAN_MCR_DBF   (1u << 16)

#define CAN_MSR      0x004u
#define CAN_MSR_INAK (1u << 0)
#define CAN_MSR_SLAK (1u << 1)

#define CAN_TSR         0x008u
#define CAN_TSR_RQCP(m) (1u << (8 * (m)))
#define CAN_TSR_TXOK(m) (1u << (8 * (m) + 1))
#define CAN_TSR_TME(m)  (1u << (26 + (m)))
#define CAN_TSR_TME_ALL (0x7u << 26)

#define CAN_RF0R     0x00Cu
#define CAN_RFR_FMP  0x3u
#define CAN_RFR_FULL (1u << 3)
#define CAN_RFR_FOVR (1u << 4) /* rc_w1 */
#define CAN_RFR_RFOM (1u << 5)

#define CAN_ESR        0x018u
#define CAN_ESR_EWGF   (1u << 0)
#define CAN_ESR_EPVF   (1u << 1)
#define CAN_ESR_BOFF   (1u << 2)
#define CAN_ESR_TEC(v) (((v) >> 16) & 0xFFu)
#define CAN_ESR_REC(v) (((v) >> 24) & 0xFFu)

#define CAN_BTR        0x01Cu
#define CAN_BTR_BRP(v) ((v)-1u)
#define CAN_BTR_TS1(v) (((v)-1u) << 16)
#define CAN_BTR_TS2(v) (((v)-1u) << 20)
#define CAN_BTR_SJW(v) (((v)-1u) << 24)

/* transmit mailbox m (0..2), receive FIFO f (0..1) */
#define CAN_TIR(m)      (0x180u + 0x10u * (m))
#define CAN_TDTR(m)     (0x184u + 0x10u * (m))
#define CAN_TDLR(m)     (0x188u + 0x10u * (m))
#define CAN_TDHR(m)     (0x18Cu + 0x10u * (m))
#define CAN_RIR(f)      (0x1B0u + 0x10u * (f))
#define CAN_RDTR(f)     (0x1B4u + 0x10u * (f))
#define CAN_RDLR(f)     (0x1B8u + 0x10u * (f))
#define CAN_RDHR(f)     (0x1BCu + 0x10u * (f))
#define CAN_IR_TXRQ     (1u << 0)
#define CAN_IR_RTR      (1u << 1)
#define CAN_IR_IDE      (1u << 2)
#define CAN_IR_STID(id) ((uint32_t)(id) << 21)
#define CAN_IR_EXID(id) ((uint32_t)(id) << 3)
#define CAN_DTR_DLC     0xFu

#define CAN_FMR               0x200u
#define CAN_FMR_FINIT         (1u << 0)
#define CAN_FM1R              0x204u /* 1: identifier list mode */
#define CAN_FS1R              0x20Cu /* 1: single 32-bit scale */
#define CAN_FFA1R             0x214u /* 0: FIFO 0 */
#define CAN_FA1R              0x21Cu /* 1: active */
#define CAN_FR1(b)            (0x240u + 8u * (b))
#define CAN_FR2(b)            (0x244u + 8u * (b))
#define CAN_FILTER_BANKS_CAN1 14u /* CAN2SB at its reset value: banks 0..13 are CAN1's */

#endif
