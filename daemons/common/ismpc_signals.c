#include "ismpc_signals.h"

#include <string.h>

static volatile sig_atomic_t stop_flag;

static void on_stop_signal(int sig)
{
    (void)sig;
    stop_flag = 1;
}

void ismpc_signals_catch_stop(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal; /* no SA_RESTART: blocking waits return with EINTR */
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

void ismpc_signals_default(void)
{
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
}

int ismpc_signals_stop_requested(void)
{
    return stop_flag != 0;
}

void ismpc_signals_request_stop(void)
{
    stop_flag = 1;
}

const volatile sig_atomic_t *ismpc_signals_stop_flag(void)
{
    return &stop_flag;
}
