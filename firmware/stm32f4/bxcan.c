/* SPDX-License-Identifier: Apache-2.0 */
#include "firmware/stm32f4/bxcan.h"

#include <string.h>

#include "firmware/stm32f4/bxcan_regs.h"
#include "hal/can_error.h"

#define TQ_MIN         8u
#define TQ_MAX         25u
#define TS1_MAX        16u
#define TS2_MAX        8u
#define BRP_MAX        1024u
#define TX_MAILBOXES   3
#define ESR_STATE_BITS (CAN_ESR_BOFF | CAN_ESR_EPVF | CAN_ESR_EWGF)

static uint32_t abs_diff(uint32_t a, uint32_t b)
{
    return a > b ? a - b : b - a;
}

bool bxcan_bit_timing(uint32_t apb1_hz, uint32_t bitrate, bxcan_timing *t)
{
    bool found = false;
    uint32_t best_err = 0;
    if (bitrate == 0)
        return false;
    for (uint32_t brp = 1; brp <= BRP_MAX; brp++) {
        if (apb1_hz % (brp * bitrate) != 0)
            continue;
        const uint32_t tq = apb1_hz / (brp * bitrate);
        if (tq < TQ_MIN || tq > TQ_MAX)
            continue;
        uint32_t ts2 = (tq * (1000u - BXCAN_SAMPLE_PERMILLE) + 500u) / 1000u;
        ts2 = ts2 < 1 ? 1 : ts2 > TS2_MAX ? TS2_MAX : ts2;
        uint32_t ts1 = tq - 1u - ts2;
        if (ts1 > TS1_MAX) {
            ts1 = TS1_MAX;
            ts2 = tq - 1u - ts1;
            if (ts2 > TS2_MAX)
                continue;
        }
        const uint32_t sp = (1000u * (1u + ts1) + tq / 2u) / tq;
        const uint32_t err = abs_diff(sp, BXCAN_SAMPLE_PERMILLE);
        /* brp rises, so a tie keeps the earlier: more quanta */
        if (!found || err < best_err) {
            *t = (bxcan_timing){brp, ts1, ts2, 1, sp};
            best_err = err;
            found = true;
        }
    }
    return found;
}

uint32_t bxcan_btr(const bxcan_timing *t)
{
    return CAN_BTR_BRP(t->brp) | CAN_BTR_TS1(t->ts1) | CAN_BTR_TS2(t->ts2) | CAN_BTR_SJW(t->sjw);
}

static bool wait_msr(uint32_t mask, uint32_t value)
{
    for (uint32_t i = 0; i < BXCAN_INIT_POLLS; i++)
        if ((bxcan_read(CAN_MSR) & mask) == value)
            return true;
    return false;
}

static uint32_t filter_word(uint32_t id, bool extended)
{
    return extended ? CAN_IR_EXID(id) | CAN_IR_IDE : CAN_IR_STID(id);
}

/* Identifier list, 32-bit scale, two IDs per bank, all to FIFO 0. */
static void set_filters(const bxcan_config *c)
{
    bxcan_write(CAN_FMR, bxcan_read(CAN_FMR) | CAN_FMR_FINIT);
    const uint32_t banks = ((uint32_t)c->n_ids + 1u) / 2u;
    const uint32_t mask = (1u << banks) - 1u;
    bxcan_write(CAN_FA1R, bxcan_read(CAN_FA1R) & ~((1u << CAN_FILTER_BANKS_CAN1) - 1u));
    bxcan_write(CAN_FM1R, bxcan_read(CAN_FM1R) | mask);
    bxcan_write(CAN_FS1R, bxcan_read(CAN_FS1R) | mask);
    bxcan_write(CAN_FFA1R, bxcan_read(CAN_FFA1R) & ~mask);
    for (uint32_t b = 0; b < banks; b++) {
        const int i = (int)(2 * b);
        const uint32_t w1 = filter_word(c->ids[i], c->extended[i]);
        /* an odd count repeats the last ID in the bank's second slot */
        const int j = i + 1 < c->n_ids ? i + 1 : i;
        bxcan_write(CAN_FR1(b), w1);
        bxcan_write(CAN_FR2(b), filter_word(c->ids[j], c->extended[j]));
    }
    bxcan_write(CAN_FA1R, bxcan_read(CAN_FA1R) | mask);
    bxcan_write(CAN_FMR, bxcan_read(CAN_FMR) & ~CAN_FMR_FINIT);
}

/* One frame into mailbox m: the data first, the request last. */
static void load_mailbox(int m, const can_frame *f)
{
    uint32_t lo = 0, hi = 0;
    for (int i = 0; i < 4 && i < f->len; i++)
        lo |= (uint32_t)f->data[i] << (8 * i);
    for (int i = 4; i < 8 && i < f->len; i++)
        hi |= (uint32_t)f->data[i] << (8 * (i - 4));
    bxcan_write(CAN_TDTR(m), f->len & CAN_DTR_DLC);
    bxcan_write(CAN_TDLR(m), lo);
    bxcan_write(CAN_TDHR(m), hi);
    bxcan_write(CAN_TIR(m),
                filter_word(f->id, f->extended) | (f->remote ? CAN_IR_RTR : 0) | CAN_IR_TXRQ);
}

static int free_mailbox(void)
{
    const uint32_t tsr = bxcan_read(CAN_TSR);
    for (int m = 0; m < TX_MAILBOXES; m++)
        if (tsr & CAN_TSR_TME(m))
            return m;
    return -1;
}

int bxcan_send_raw(const can_frame *f, int n)
{
    int sent = 0;
    for (int i = 0; i < n; i++) {
        const int m = free_mailbox();
        if (m < 0)
            break;
        load_mailbox(m, &f[i]);
        sent++;
    }
    return sent;
}

static can_status bx_send(can_port *base, const can_frame *f)
{
    bxcan_port *p = (bxcan_port *)base;
    if (!can_frame_valid(f) || f->error) {
        p->st.tx_errors++;
        return CAN_E_ARG;
    }
    if (bxcan_read(CAN_ESR) & CAN_ESR_BOFF) {
        p->st.tx_errors++;
        return CAN_E_DOWN;
    }
    const int m = free_mailbox();
    if (m < 0) {
        p->st.tx_full++;
        return CAN_E_FULL;
    }
    load_mailbox(m, f);
    p->st.tx_frames++;
    return CAN_OK;
}

/* New error states and a FIFO overrun become pending error frames. */
static void check_errors(bxcan_port *p)
{
    const uint32_t esr = bxcan_read(CAN_ESR) & ESR_STATE_BITS;
    const uint32_t rising = esr & ~p->esr_seen;
    p->esr_seen = esr;
    if (rising & CAN_ESR_BOFF) {
        p->pending_errs |= CAN_ERRF_BUSOFF;
        p->st.bus_off++;
    } else if (rising & (CAN_ESR_EPVF | CAN_ESR_EWGF)) {
        p->pending_errs |= CAN_ERRF_CRTL;
        p->pending_crtl |= (rising & CAN_ESR_EPVF)
                               ? CAN_ERRF_CRTL_RX_PASSIVE | CAN_ERRF_CRTL_TX_PASSIVE
                               : CAN_ERRF_CRTL_RX_WARNING | CAN_ERRF_CRTL_TX_WARNING;
    }
    if (bxcan_read(CAN_RF0R) & CAN_RFR_FOVR) {
        bxcan_write(CAN_RF0R, CAN_RFR_FOVR); /* write 1 to clear */
        p->overruns++;
        p->st.rx_dropped++;
        p->pending_errs |= CAN_ERRF_CRTL;
        p->pending_crtl |= CAN_ERRF_CRTL_RX_OVERFLOW;
    }
}

static void read_fifo0(can_frame *f)
{
    const uint32_t rir = bxcan_read(CAN_RIR(0));
    const uint32_t lo = bxcan_read(CAN_RDLR(0)), hi = bxcan_read(CAN_RDHR(0));
    memset(f, 0, sizeof *f);
    f->extended = (rir & CAN_IR_IDE) != 0;
    f->id = f->extended ? (rir >> 3) & HAL_CAN_EFF_MASK : (rir >> 21) & HAL_CAN_SFF_MASK;
    f->remote = (rir & CAN_IR_RTR) != 0;
    const uint32_t dlc = bxcan_read(CAN_RDTR(0)) & CAN_DTR_DLC;
    f->len = (uint8_t)(dlc > HAL_CAN_MAX_DLEN ? HAL_CAN_MAX_DLEN : dlc);
    for (int i = 0; i < 8; i++)
        f->data[i] = (uint8_t)((i < 4 ? lo >> (8 * i) : hi >> (8 * (i - 4))) & 0xFFu);
    if (f->remote)
        memset(f->data, 0, sizeof f->data);
    bxcan_write(CAN_RF0R, CAN_RFR_RFOM); /* release the output mailbox */
}

static can_status bx_recv(can_port *base, can_frame *f, int timeout_us)
{
    (void)timeout_us; /* polled: never waits */
    bxcan_port *p = (bxcan_port *)base;
    check_errors(p);
    if (p->pending_errs) {
        memset(f, 0, sizeof *f);
        f->error = true;
        f->id = p->pending_errs;
        f->len = HAL_CAN_MAX_DLEN;
        f->data[CAN_ERRF_CRTL_BYTE] = p->pending_crtl;
        p->pending_errs = 0;
        p->pending_crtl = 0;
        p->st.error_frames++;
        return CAN_OK;
    }
    if ((bxcan_read(CAN_RF0R) & CAN_RFR_FMP) == 0)
        return CAN_E_AGAIN;
    read_fifo0(f);
    p->st.rx_frames++;
    return CAN_OK;
}

static void bx_stats(const can_port *base, can_stats *out)
{
    *out = ((const bxcan_port *)base)->st;
}

static void bx_close(can_port *base)
{
    (void)base;
    bxcan_write(CAN_MCR, bxcan_read(CAN_MCR) | CAN_MCR_INRQ); /* off the bus */
}

static const can_port_ops bx_ops = {bx_send, bx_recv, bx_stats, bx_close};

can_status bxcan_init(bxcan_port *p, const bxcan_config *c)
{
    memset(p, 0, sizeof *p);
    p->base.ops = &bx_ops;
    bxcan_timing t;
    if (c->n_ids < 1 || c->n_ids > BXCAN_MAX_IDS || !bxcan_bit_timing(c->apb1_hz, c->bitrate, &t))
        return CAN_E_ARG;
    bxcan_write(CAN_MCR, (bxcan_read(CAN_MCR) & ~CAN_MCR_SLEEP) | CAN_MCR_INRQ);
    if (!wait_msr(CAN_MSR_INAK | CAN_MSR_SLAK, CAN_MSR_INAK))
        return CAN_E_IO;
    bxcan_write(CAN_MCR, CAN_MCR_INRQ | CAN_MCR_ABOM | CAN_MCR_TXFP | CAN_MCR_RFLM);
    bxcan_write(CAN_BTR, bxcan_btr(&t));
    set_filters(c);
    bxcan_write(CAN_MCR, bxcan_read(CAN_MCR) & ~CAN_MCR_INRQ);
    if (!wait_msr(CAN_MSR_INAK, 0))
        return CAN_E_IO;
    return CAN_OK;
}
