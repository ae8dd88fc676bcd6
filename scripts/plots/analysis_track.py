#!/usr/bin/python3
"""Figure of `fgc analyse track` from the files it wrote into DIR:
track_displacement.png (paper Fig. 6e): horizontal (forward travel) and vertical
(detrended, positive up) displacement over the run, and per-cycle mean +- std bands
per group. Usage: analysis_track.py DIR"""
import csv
import json
import os
import sys

import fgc_style as st
import numpy as np

COLORS = {'fgc': '#1f77b4', 'no_fgc': '#d62728'}
LABELS = {'fgc': 'FGC', 'no_fgc': 'No FGC'}


def main(d):
    with open(os.path.join(d, 'track.json')) as f:
        res = json.load(f)
    series = {}
    with open(os.path.join(d, 'track_series.csv')) as f:
        for r in csv.DictReader(f):
            s = series.setdefault(r['file'], {'group': r['group'], 't': [], 'fw': [], 'v': []})
            s['t'].append(float(r['time_s']))
            s['fw'].append(float(r['forward_mm']))
            s['v'].append(float(r['vertical_detrended_mm']))
    bands = {}
    with open(os.path.join(d, 'track_bands.csv')) as f:
        for r in csv.DictReader(f):
            b = bands.setdefault(r['group'], {k: [] for k in ['p', 'fm', 'fs', 'vm', 'vs']})
            b['p'].append(float(r['phase_s']))
            b['fm'].append(float(r['forward_mean_mm']))
            b['fs'].append(float(r['forward_std_mm']))
            b['vm'].append(float(r['vertical_mean_mm']))
            b['vs'].append(float(r['vertical_std_mm']))
            b['n'] = int(r['cycles'])
    T = res['method']['period_s']
    fig, axs = st.figure(4, 1, height_mm=190)
    axs = axs[:, 0]
    for name, s in series.items():
        g, t = s['group'], np.array(s['t'])
        info = res['files'][name]
        axs[0].plot(t, s['fw'], color=COLORS[g], lw=0.9,
                    label='%s: %s (%.2f mm/s)' % (LABELS[g], name, info['speed_mm_s']))
        axs[1].plot(t, s['v'], color=COLORS[g], lw=0.8,
                    label='%s: spread %.1f mm (5-95 %%)' % (LABELS[g], info['vertical_spread_mm']))
        for k in range(info['cycles'] + 1):
            for ax in (axs[0], axs[1]):
                ax.axvline(k * T, color=COLORS[g], lw=0.3, alpha=0.5)
    for g, b in bands.items():
        p = np.array(b['p'])
        for ax, m, sd in ((axs[2], b['fm'], b['fs']), (axs[3], b['vm'], b['vs'])):
            m, sd = np.array(m), np.array(sd)
            ax.plot(p, m, color=COLORS[g], label='%s: mean ± std, %d cycles' % (LABELS[g], b['n']))
            ax.fill_between(p, m - sd, m + sd, color=COLORS[g], alpha=0.25, lw=0)
    axs[0].set_ylabel('forward displacement (mm)')
    axs[1].set_ylabel('vertical, detrended,\npositive up (mm)')
    axs[2].set_ylabel('forward, per cycle (mm)')
    axs[3].set_ylabel('vertical, per cycle (mm)')
    for ax in axs[:2]:
        ax.set_xlabel('time from run start (s); thin lines: cycle boundaries')
    for ax in axs[2:]:
        ax.set_xlabel('time within cycle (s), T = %.2f s' % T)
    for ax in axs:
        ax.grid(True)
        st.legend(ax, ncol=1)
    st.save(fig, os.path.join(d, 'track_displacement.png'))


if __name__ == '__main__':
    main(sys.argv[1])
