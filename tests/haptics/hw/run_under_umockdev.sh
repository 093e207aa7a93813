#!/bin/sh
# Runs a test program with libumockdev-preload (as umockdev-wrapper does). Under ASan the
# preload comes before the ASan runtime, so the link-order check is switched off here too
# (CI's own ASAN_OPTIONS, if any, follow and win).
ASAN_OPTIONS="verify_asan_link_order=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export ASAN_OPTIONS
exec "$UMOCKDEV_WRAPPER" "$@"
