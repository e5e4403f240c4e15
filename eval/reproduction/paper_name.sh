#!/usr/bin/env bash
# Prints the paper's name of a --method (contextual/registry.cc's table), for run labels.
case "$1" in
  dr) echo DR ;; concat) echo Concat ;; da) echo DA ;; dma) echo DMA ;;
  dma_pearl) echo DMA-Pearl ;; dma_star) echo 'DMA*' ;; dma_star_sh) echo 'DMA*-SH' ;;
  amago) echo Amago ;; amago_reduced) echo 'Amago (reduced)' ;;
  *) echo "paper_name.sh: unknown method '$1'" >&2; exit 2 ;;
esac
