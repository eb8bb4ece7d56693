#!/usr/bin/env bash
# Best effort: lets LCM's UDP sockets buffer bursts of large (fragmented) messages. Harmless if refused
# (not root, or a container that forbids it): the stack still works, large bursts may drop.
want=2097152
cur=$(cat /proc/sys/net/core/rmem_max 2>/dev/null || echo 0)
if [ "$cur" -lt "$want" ] && [ "$(id -u)" -eq 0 ]; then
  sysctl -q -w net.core.rmem_max=$want net.core.rmem_default=$want 2>/dev/null ||
    echo "[net] note: could not raise net.core.rmem_max (large LCM bursts may drop)" >&2
fi
exit 0
