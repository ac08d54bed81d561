/* SPDX-License-Identifier: Apache-2.0 */
#include "tests/firmware/stm32f4/bxcan_model.h"

#include <string.h>

#include "firmware/stm32f4/bxcan.h"
#include "firmware/stm32f4/bxcan_regs.h"

bxcan_model model;

#define MCR_RESET 0x00010002u
#define MSR_RESET 0x00000C02u
#define TSR_RESET 0x1C000000u
#define BTR_RESET 0x01230000u
#define FMR_RESET 0x2A1C0E01u

void model_reset(void)
{
    memset(&model, 0, sizeof model);
    model.mcr = MCR_RESET;
    model.msr = MSR_RESET;
    model.tsr = TSR_RESET;
    model.btr = BTR_RESET;
    model.fmr = FMR_RESET;
    model.ack_init = true;
}

static uint32_t frame_word(const can_frame *f)
{
    return (f->extended ? CAN_IR_EXID(f->id) | CAN_IR_IDE : CAN_IR_STID(f->id)) |
           (f->remote ? CAN_IR_RTR : 0);
}

static bool filters_pass(uint32_t w)
{
    for (int b = 0; b < MODEL_BANKS; b++) {
        const uint32_t bit = 1u << b;
        if (!(model.fa1r & bit) || !(model.fm1r & bit) || !(model.fs1r & bit) ||
            (model.ffa1r & bit))
            continue; /* only 32-bit identifier lists to FIFO 0 are modelled */
        if (model.fr[b][0] == w || model.fr[b][1] == w)
            return true;
    }
    return false;
}

bool model_deliver(const can_frame *f)
{
    if ((model.msr & CAN_MSR_INAK) || !filters_pass(frame_word(f)))
        return false;
    uint32_t lo = 0, hi = 0;
    for (int i = 0; i < f->len && i < 8; i++) {
        if (i < 4)
            lo |= (uint32_t)f->data[i] << (8 * i);
        else
            hi |= (uint32_t)f->data[i] << (8 * (i - 4));
    }
    int at = model.fifo_n;
    if (model.fifo_n == 3) {
        model.rf0r |= CAN_RFR_FOVR;
        if (model.mcr & CAN_MCR_RFLM)
            return true; /* locked: the new frame is lost */
        at = 2;          /* the newest is overwritten */
    } else {
        model.fifo_n++;
    }
    model.rir[at] = frame_word(f);
    model.rdtr[at] = f->len;
    model.rdlr[at] = lo;
    model.rdhr[at] = hi;
    return true;
}

void model_transmit(void)
{
    if (model.stalled || (model.esr & CAN_ESR_BOFF))
        return;
    for (int m = 0; m < 3; m++) {
        if (model.tsr & CAN_TSR_TME(m))
            continue;
        can_frame *f = &model.sent[model.n_sent < MODEL_SENT ? model.n_sent++ : MODEL_SENT - 1];
        memset(f, 0, sizeof *f);
        f->extended = (model.tir[m] & CAN_IR_IDE) != 0;
        f->id = f->extended ? model.tir[m] >> 3 : model.tir[m] >> 21;
        f->remote = (model.tir[m] & CAN_IR_RTR) != 0;
        f->len = (uint8_t)(model.tdtr[m] & CAN_DTR_DLC);
        for (int i = 0; i < 8; i++)
            f->data[i] =
                (uint8_t)(i < 4 ? model.tdlr[m] >> (8 * i) : model.tdhr[m] >> (8 * (i - 4)));
        model.tir[m] &= ~CAN_IR_TXRQ;
        model.tsr |= CAN_TSR_TME(m) | CAN_TSR_RQCP(m) | CAN_TSR_TXOK(m);
    }
}

static void write_mcr(uint32_t v)
{
    if (v & CAN_MCR_RESET) {
        model_reset();
        return;
    }
    model.mcr = v;
    if ((v & CAN_MCR_INRQ) && !(v & CAN_MCR_SLEEP)) {
        if (model.ack_init)
            model.msr = (model.msr | CAN_MSR_INAK) & ~CAN_MSR_SLAK;
    } else if (!(v & CAN_MCR_INRQ) && !model.rx_stuck) {
        model.msr &= ~CAN_MSR_INAK;
        if (v & CAN_MCR_SLEEP)
            model.msr |= CAN_MSR_SLAK;
        else
            model.msr &= ~CAN_MSR_SLAK;
    }
}

static uint32_t *filter_config(uint32_t offset)
{
    switch (offset) {
    case CAN_FM1R:
        return &model.fm1r;
    case CAN_FS1R:
        return &model.fs1r;
    case CAN_FFA1R:
        return &model.ffa1r;
    default:
        return NULL;
    }
}

static void write_tir(int m, uint32_t v)
{
    if (!(model.tsr & CAN_TSR_TME(m))) {
        model.refused_writes++; /* a pending mailbox is write-protected */
        return;
    }
    model.tir[m] = v;
    if (v & CAN_IR_TXRQ)
        model.tsr &= ~CAN_TSR_TME(m);
}

static void write_rf0r(uint32_t v)
{
    if (v & CAN_RFR_FOVR)
        model.rf0r &= ~CAN_RFR_FOVR;
    if ((v & CAN_RFR_RFOM) && model.fifo_n > 0) {
        for (int i = 1; i < model.fifo_n; i++) {
            model.rir[i - 1] = model.rir[i];
            model.rdtr[i - 1] = model.rdtr[i];
            model.rdlr[i - 1] = model.rdlr[i];
            model.rdhr[i - 1] = model.rdhr[i];
        }
        model.fifo_n--;
    }
}

static bool write_mailbox(uint32_t offset, uint32_t v)
{
    for (int m = 0; m < 3; m++) {
        uint32_t *reg = offset == CAN_TDTR((uint32_t)m)   ? &model.tdtr[m]
                        : offset == CAN_TDLR((uint32_t)m) ? &model.tdlr[m]
                        : offset == CAN_TDHR((uint32_t)m) ? &model.tdhr[m]
                                                          : NULL;
        if (offset == CAN_TIR((uint32_t)m)) {
            write_tir(m, v);
            return true;
        }
        if (reg) {
            if (model.tsr & CAN_TSR_TME(m))
                *reg = v;
            else
                model.refused_writes++;
            return true;
        }
    }
    return false;
}

static void write_filter_bank(uint32_t offset, uint32_t v)
{
    const uint32_t b = (offset - CAN_FR1(0)) / 8u, slot = (offset - CAN_FR1(0)) % 8u / 4u;
    if (b >= MODEL_BANKS)
        return;
    if (!(model.fmr & CAN_FMR_FINIT) && (model.fa1r & (1u << b))) {
        model.refused_writes++;
        return;
    }
    model.fr[b][slot] = v;
}

void bxcan_write(uint32_t offset, uint32_t v)
{
    uint32_t *cfg = filter_config(offset);
    if (offset == CAN_MCR) {
        write_mcr(v);
    } else if (offset == CAN_BTR) {
        if (model.msr & CAN_MSR_INAK) {
            model.btr = v;
            model.btr_written_in_init++;
        } else {
            model.refused_writes++;
        }
    } else if (offset == CAN_TSR) {
        model.tsr &= ~(v & (CAN_TSR_RQCP(0) | CAN_TSR_RQCP(1) | CAN_TSR_RQCP(2)));
    } else if (offset == CAN_RF0R) {
        write_rf0r(v);
    } else if (offset == CAN_FMR) {
        model.fmr = v;
    } else if (cfg) {
        if (model.fmr & CAN_FMR_FINIT)
            *cfg = v;
        else
            model.refused_writes++;
    } else if (offset == CAN_FA1R) {
        model.fa1r = v;
    } else if (offset >= CAN_FR1(0) && offset < CAN_FR1(MODEL_BANKS)) {
        write_filter_bank(offset, v);
    } else if (!write_mailbox(offset, v)) {
        model.refused_writes++; /* a register the driver has no business writing */
    }
}

uint32_t bxcan_read(uint32_t offset)
{
    switch (offset) {
    case CAN_MCR:
        return model.mcr;
    case CAN_MSR:
        return model.msr;
    case CAN_TSR:
        return model.tsr;
    case CAN_RF0R:
        return (model.rf0r & ~CAN_RFR_FMP) | (uint32_t)model.fifo_n |
               (model.fifo_n == 3 ? CAN_RFR_FULL : 0);
    case CAN_ESR:
        return model.esr;
    case CAN_BTR:
        return model.btr;
    case CAN_FMR:
        return model.fmr;
    case CAN_FM1R:
        return model.fm1r;
    case CAN_FS1R:
        return model.fs1r;
    case CAN_FFA1R:
        return model.ffa1r;
    case CAN_FA1R:
        return model.fa1r;
    case CAN_RIR(0):
        return model.fifo_n ? model.rir[0] : 0;
    case CAN_RDTR(0):
        return model.fifo_n ? model.rdtr[0] : 0;
    case CAN_RDLR(0):
        return model.fifo_n ? model.rdlr[0] : 0;
    case CAN_RDHR(0):
        return model.fifo_n ? model.rdhr[0] : 0;
    default:
        return 0;
    }
}
