/* SPDX-License-Identifier: Apache-2.0 */
#include "hal/can_error.h"

#include <stdbool.h>

#define BIT(c) (1u << (c))

typedef struct {
    const char *name;
    can_error_action action;
} class_row;

static const class_row classes[CAN_EC_COUNT] = {
    [CAN_EC_RX_OVERRUN] = {"rx_overrun", CAN_EA_TOLERATE},
    [CAN_EC_TX_OVERFLOW] = {"tx_overflow", CAN_EA_TOLERATE},
    [CAN_EC_WARNING] = {"warning", CAN_EA_TOLERATE},
    [CAN_EC_PASSIVE] = {"passive", CAN_EA_TOLERATE},
    [CAN_EC_ACTIVE] = {"active", CAN_EA_INFO},
    [CAN_EC_LOST_ARBITRATION] = {"lost_arbitration", CAN_EA_INFO},
    [CAN_EC_PROTOCOL] = {"protocol", CAN_EA_TOLERATE},
    [CAN_EC_NO_ACK] = {"no_ack", CAN_EA_TOLERATE},
    [CAN_EC_TX_TIMEOUT] = {"tx_timeout", CAN_EA_TOLERATE},
    [CAN_EC_RESTARTED] = {"restarted", CAN_EA_TOLERATE},
    [CAN_EC_BUS_OFF] = {"bus_off", CAN_EA_SAFE_STATE},
    [CAN_EC_TRANSCEIVER] = {"transceiver", CAN_EA_SAFE_STATE},
    [CAN_EC_CONTROLLER] = {"controller", CAN_EA_SAFE_STATE},
};

/* The id bits that name a class by themselves. */
static const struct {
    uint32_t bits;
    can_error_class c;
} id_classes[] = {
    {CAN_ERRF_TX_TIMEOUT, CAN_EC_TX_TIMEOUT},
    {CAN_ERRF_LOSTARB, CAN_EC_LOST_ARBITRATION},
    {CAN_ERRF_PROT | CAN_ERRF_BUSERROR, CAN_EC_PROTOCOL},
    {CAN_ERRF_TRX, CAN_EC_TRANSCEIVER},
    {CAN_ERRF_ACK, CAN_EC_NO_ACK},
    {CAN_ERRF_BUSOFF, CAN_EC_BUS_OFF},
    {CAN_ERRF_RESTARTED, CAN_EC_RESTARTED},
};

/* data[1] of a controller-problem frame. */
static const struct {
    uint8_t bits;
    can_error_class c;
} crtl_classes[] = {
    {CAN_ERRF_CRTL_RX_OVERFLOW, CAN_EC_RX_OVERRUN},
    {CAN_ERRF_CRTL_TX_OVERFLOW, CAN_EC_TX_OVERFLOW},
    {CAN_ERRF_CRTL_RX_WARNING | CAN_ERRF_CRTL_TX_WARNING, CAN_EC_WARNING},
    {CAN_ERRF_CRTL_RX_PASSIVE | CAN_ERRF_CRTL_TX_PASSIVE, CAN_EC_PASSIVE},
    {CAN_ERRF_CRTL_ACTIVE, CAN_EC_ACTIVE},
};

static uint32_t controller_classes(const can_frame *f)
{
    const uint8_t d = f->len > CAN_ERRF_CRTL_BYTE ? f->data[CAN_ERRF_CRTL_BYTE] : 0u;
    uint32_t m = 0;
    for (size_t i = 0; i < sizeof crtl_classes / sizeof crtl_classes[0]; i++)
        if (d & crtl_classes[i].bits)
            m |= BIT(crtl_classes[i].c);
    return m ? m : BIT(CAN_EC_CONTROLLER); /* unspecified */
}

uint32_t can_error_classes(const can_frame *f)
{
    if (!f->error)
        return 0;
    uint32_t m = 0;
    for (size_t i = 0; i < sizeof id_classes / sizeof id_classes[0]; i++)
        if (f->id & id_classes[i].bits)
            m |= BIT(id_classes[i].c);
    if (f->id & CAN_ERRF_CRTL)
        m |= controller_classes(f);
    /* CAN_ERRF_CNT alone carries error counters, no event; nothing known: a controller problem */
    const bool counters_only = f->id == CAN_ERRF_CNT;
    return m || counters_only ? m : BIT(CAN_EC_CONTROLLER);
}

can_error_action can_error_policy(can_error_class c)
{
    return (unsigned)c < CAN_EC_COUNT ? classes[c].action : CAN_EA_SAFE_STATE;
}

can_error_action can_error_mask_action(uint32_t m)
{
    can_error_action worst = CAN_EA_INFO;
    for (int c = 0; c < CAN_EC_COUNT; c++)
        if ((m & BIT(c)) && classes[c].action > worst)
            worst = classes[c].action;
    return worst;
}

const char *can_error_class_name(can_error_class c)
{
    return (unsigned)c < CAN_EC_COUNT ? classes[c].name : "unknown";
}
