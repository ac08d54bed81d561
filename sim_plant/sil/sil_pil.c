/* SPDX-License-Identifier: Apache-2.0 */
#include "sim_plant/sil/sil_pil.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "firmware/profile_bin.h"

#define PROFILE_FLASH_ADDR "0x080E0000" /* firmware/stm32f4/stm32f405.ld: sector 11 */
#define TEXT_MAX           4096
/* one instruction per nanosecond of emulated time; sleep, align and auto
 * shift were no faster here (the link's latency is in QEMU's USART) */
#define QEMU_ICOUNT "shift=0"
#define STR_(x)     #x
#define STR(x)      STR_(x)
#define OUT_MAX     (64 * CANLINK_MAX_MSG)

struct sil_pil {
    pid_t qemu;
    int fd;
    char dir[64];
    char sock_path[96], bin_path[96];
    canlink_decoder dec;
    char text[TEXT_MAX];
    size_t text_len;
    bool ready;
    uint8_t pend[512]; /* bytes read and not decoded yet */
    size_t pend_len, pend_off;
};

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void add_text(sil_pil *s, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n && s->text_len + 2 < TEXT_MAX; i++)
        s->text[s->text_len++] = (char)p[i];
    s->text[s->text_len] = '\0';
    const char ready[] = "ankle-stm32-pil: ready";
    if (n == sizeof ready - 1 && memcmp(p, ready, n) == 0)
        s->ready = true;
    if (s->text_len + 2 < TEXT_MAX) {
        s->text[s->text_len++] = '\n';
        s->text[s->text_len] = '\0';
    }
}

static int write_profile(sil_pil *s, const prof_profile *p, char *err, size_t n)
{
    uint8_t bin[PROF_BIN_SIZE];
    prof_bin_encode(p, bin);
    FILE *f = fopen(s->bin_path, "wb");
    if (!f || fwrite(bin, 1, sizeof bin, f) != sizeof bin || fclose(f) != 0) {
        snprintf(err, n, "PIL: cannot write %s: %s", s->bin_path, strerror(errno));
        return -1;
    }
    return 0;
}

static int listen_on(sil_pil *s, char *err, size_t n)
{
    struct sockaddr_un a = {.sun_family = AF_UNIX};
    snprintf(a.sun_path, sizeof a.sun_path, "%s", s->sock_path);
    const int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0 || bind(fd, (struct sockaddr *)&a, sizeof a) != 0 || listen(fd, 1) != 0) {
        snprintf(err, n, "PIL: cannot listen on %s: %s", s->sock_path, strerror(errno));
        if (fd >= 0)
            close(fd);
        return -1;
    }
    return fd;
}

static pid_t spawn_qemu(const sil_pil *s, const char *image, const char *qemu)
{
    char serial[160], loader[200];
    snprintf(serial, sizeof serial, "unix:%s", s->sock_path);
    snprintf(loader, sizeof loader, "loader,file=%s,addr=%s", s->bin_path, PROFILE_FLASH_ADDR);
    const pid_t pid = fork();
    if (pid != 0)
        return pid;
    /* QEMU's own messages go to stderr; its standard input is not the SIL's */
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0)
        dup2(null, 0);
    char *const argv[] = {(char *)qemu,  "-M",      "netduinoplus2", "-display", "none",
                          "-monitor",    "none",    "-serial",       serial,     "-kernel",
                          (char *)image, "-device", loader,          "-icount",  QEMU_ICOUNT,
                          "-no-reboot",  NULL};
    execvp(qemu, argv);
    fprintf(stderr, "ankle-sil: cannot run %s: %s\n", qemu, strerror(errno));
    _exit(127);
}

/* Wait for the connection from QEMU, or its exit. */
static int accept_qemu(sil_pil *s, int lfd, char *err, size_t n)
{
    const double until = mono_s() + SIL_PIL_BOOT_S;
    while (mono_s() < until) {
        struct pollfd p = {lfd, POLLIN, 0};
        if (poll(&p, 1, 100) > 0) {
            s->fd = accept(lfd, NULL, NULL);
            return s->fd >= 0 ? 0 : -1;
        }
        int st;
        if (waitpid(s->qemu, &st, WNOHANG) == s->qemu) {
            s->qemu = 0;
            snprintf(err, n, "PIL: QEMU exited before connecting (status %d)",
                     WIFEXITED(st) ? WEXITSTATUS(st) : -1);
            return -1;
        }
    }
    snprintf(err, n, "PIL: QEMU did not connect within %.0f s", SIL_PIL_BOOT_S);
    return -1;
}

/* One decoded message: frames go to port (stamped t_us), TEXT to the
 * text. True when it is what the caller waits for: want (a kind), or with
 * want 0 the image's "ready". */
static bool take(sil_pil *s, int want, can_port *port, uint64_t t_us)
{
    can_frame f;
    if (s->dec.kind == CANLINK_TEXT)
        add_text(s, s->dec.payload, s->dec.len);
    else if (s->dec.kind == CANLINK_FRAME && port &&
             canlink_decode_frame(s->dec.payload, s->dec.len, t_us, &f))
        can_send(port, &f);
    return want ? s->dec.kind == want : s->ready;
}

/* Read and decode until take() says so (1), wait_s passed (0) or the link
 * ended (-1: QEMU exited or closed it). Bytes after the message stay for
 * the next call. */
static int read_until(sil_pil *s, int want, double wait_s, can_port *port, uint64_t t_us)
{
    const double until = mono_s() + wait_s;
    for (;;) {
        while (s->pend_off < s->pend_len)
            if (canlink_decoder_push(&s->dec, s->pend[s->pend_off++]) && take(s, want, port, t_us))
                return 1;
        const double left = until - mono_s();
        if (left <= 0)
            return 0;
        struct pollfd p = {s->fd, POLLIN, 0};
        const int pr = poll(&p, 1, (int)(left * 1000) + 1);
        if (pr < 0 && errno == EINTR)
            continue;
        if (pr <= 0)
            return 0;
        const ssize_t got = read(s->fd, s->pend, sizeof s->pend);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            return -1;
        s->pend_len = (size_t)got;
        s->pend_off = 0;
    }
}

sil_pil *sil_pil_start(const char *image, const char *qemu, const prof_profile *p, char *err,
                       size_t n)
{
    sil_pil *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, n, "out of memory");
        return NULL;
    }
    canlink_decoder_init(&s->dec);
    s->fd = -1;
    snprintf(s->dir, sizeof s->dir, "/tmp/ankle-pil.XXXXXX");
    if (!mkdtemp(s->dir)) {
        snprintf(err, n, "PIL: cannot make a temporary folder: %s", strerror(errno));
        free(s);
        return NULL;
    }
    snprintf(s->sock_path, sizeof s->sock_path, "%s/usart1", s->dir);
    snprintf(s->bin_path, sizeof s->bin_path, "%s/profile.bin", s->dir);
    if (access(image, R_OK) != 0) {
        snprintf(err, n, "PIL: cannot read the image %s: %s (make stm32f4)", image,
                 strerror(errno));
        sil_pil_stop(s);
        return NULL;
    }
    const int lfd = write_profile(s, p, err, n) == 0 ? listen_on(s, err, n) : -1;
    if (lfd < 0) {
        sil_pil_stop(s);
        return NULL;
    }
    s->qemu = spawn_qemu(s, image, qemu ? qemu : "qemu-system-arm");
    const int rc = s->qemu > 0 ? accept_qemu(s, lfd, err, n) : -1;
    close(lfd);
    if (rc != 0) {
        sil_pil_stop(s);
        return NULL;
    }
    if (read_until(s, 0, SIL_PIL_BOOT_S, NULL, 0) != 1) {
        snprintf(err, n, "PIL: the image did not become ready; it said: %s",
                 s->text_len ? s->text : "nothing");
        sil_pil_stop(s);
        return NULL;
    }
    return s;
}

static int write_all(int fd, const uint8_t *p, size_t n)
{
    while (n > 0) {
        const ssize_t w = send(fd, p, n, MSG_NOSIGNAL); /* QEMU gone: an error, not SIGPIPE */
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

int sil_pil_tick(sil_pil *s, can_port *port, uint32_t tick, uint8_t request, uint64_t t_us,
                 canlink_report *rep, char *err, size_t n)
{
    uint8_t out[OUT_MAX];
    size_t len = 0;
    can_frame f;
    while (len + 2 * CANLINK_MAX_MSG <= sizeof out && can_recv(port, &f, 0) == CAN_OK)
        len += canlink_encode_frame(&f, out + len);
    uint8_t t[CANLINK_TICK_SIZE];
    canlink_pack_tick(tick, request, t);
    len += canlink_encode(CANLINK_TICK, t, sizeof t, out + len);
    if (write_all(s->fd, out, len) != 0) {
        snprintf(err, n, "PIL: the link to the image closed at tick %u: %s", tick, strerror(errno));
        return -1;
    }
    const int got = read_until(s, CANLINK_DONE, SIL_PIL_REPLY_S, port, t_us);
    if (got != 1) {
        snprintf(err, n, "PIL: %s tick %u; the image said: %s",
                 got < 0 ? "the link closed (QEMU exited?) before the answer to"
                         : "no answer within " STR(SIL_PIL_REPLY_S) " s to",
                 tick, s->text_len ? s->text : "nothing");
        return -1;
    }
    canlink_unpack_report(s->dec.payload, rep);
    if (rep->tick != tick) {
        snprintf(err, n, "PIL: the image answered tick %u to tick %u", rep->tick, tick);
        return -1;
    }
    return 0;
}

const char *sil_pil_text(const sil_pil *s)
{
    return s->text;
}

uint32_t sil_pil_link_errors(const sil_pil *s)
{
    return s->dec.bad_crc + s->dec.bad_shape;
}

void sil_pil_stop(sil_pil *s)
{
    if (!s)
        return;
    if (s->fd >= 0)
        close(s->fd);
    if (s->qemu > 0) {
        kill(s->qemu, SIGTERM);
        waitpid(s->qemu, NULL, 0);
    }
    unlink(s->sock_path);
    unlink(s->bin_path);
    rmdir(s->dir);
    free(s);
}
