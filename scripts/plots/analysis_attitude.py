#!/usr/bin/python3
"""Figures of `fgc analyse attitude` from the files it wrote into DIR:
attitude_time.png (paper Fig. 6c: attitude vs time with cycle boundaries) and
attitude_violin.png (Fig. 6d: distribution per group and axis, mean max/min marked).
Usage: analysis_attitude.py DIR"""
import csv
import json
import os
import sys

import fgc_style as st
import matplotlib.pyplot as plt
import numpy as np

AXES = ['roll', 'pitch', 'yaw']
COLORS = {'fgc': '#1f77b4', 'no_fgc': '#d62728'}
LABELS = {'fgc': 'FGC', 'no_fgc': 'No FGC'}


def save(fig, path):
    st.save(fig, path)
    plt.close(fig)


def main(d):
    with open(os.path.join(d, 'attitude.json')) as f:
        res = json.load(f)
    series = {}
    with open(os.path.join(d, 'attitude_series.csv')) as f:
        for r in csv.DictReader(f):
            s = series.setdefault(r['file'], {k: [] for k in ['t', 'roll', 'pitch', 'yaw', 'cycle']})
            s['t'].append(float(r['time_from_onset_s']))
            for a in AXES:
                s[a].append(float(r[a + '_deg']))
            s['cycle'].append(int(r['cycle']))
    series = {k: {kk: np.array(vv) for kk, vv in v.items()} for k, v in series.items()}
    files = sorted(res['files'], key=lambda n: (res['files'][n]['group'] != 'no_fgc', n))

    # Fig. 6c
    fig, axs = st.figure(3, len(files), height_mm=125, sharex='col', sharey='row')
    for j, name in enumerate(files):
        info, s = res['files'][name], series[name]
        grp = info['group']
        end = info['end_s'] - info['onset_s']
        show = (s['t'] > -2.0) & (s['t'] < end + 2.0)
        for i, a in enumerate(AXES):
            ax = axs[i][j]
            ax.plot(s['t'][show], s[a][show], color='0.6', lw=0.7)
            inc = show & (s['cycle'] >= 0)
            ax.plot(np.where(inc, s['t'], np.nan), np.where(inc, s[a], np.nan),
                    color=COLORS[grp], lw=0.9)
            for c in info['per_cycle']:
                ax.axvline(c['start_s'] - info['onset_s'], color='k', lw=0.8)
            if info['per_cycle']:
                ax.axvline(info['per_cycle'][-1]['end_s'] - info['onset_s'], color='k', lw=0.8)
            ax.axvline(end, color='orange', ls='--', lw=1.0)
            ax.axhline(info[a]['mean_max_deg'], color=COLORS[grp], ls=':', lw=0.8)
            ax.axhline(info[a]['mean_min_deg'], color=COLORS[grp], ls=':', lw=0.8)
            ax.grid(alpha=0.3)
            if j == 0:
                ax.set_ylabel('%s (deg)' % a + ('\n(detrended)' if a == 'yaw' else ''))
            if i == 0:
                ax.set_title('%s: %s\nT = %.2f s, %d cycles\nend: %s' %
                             (LABELS[grp], name, info['period_s'], info['cycles'],
                              st.pretty(info['end_reason'])))
            if i == 2:
                ax.set_xlabel('time from gait onset (s)')
    fig.suptitle('black: cycle boundaries, orange: gait end,\ndotted: mean max/min')
    save(fig, os.path.join(d, 'attitude_time.png'))

    # Fig. 6d
    groups = [g for g in ['no_fgc', 'fgc'] if g in res['groups']]
    fig, axs = st.figure(3, 1, height_mm=130, sharex=True)
    for i, a in enumerate(AXES):
        ax = axs[i][0]
        data = []
        for g in groups:
            vals = np.concatenate([series[n][a][series[n]['cycle'] >= 0]
                                   for n in files if res['files'][n]['group'] == g])
            data.append(vals)
        pos = np.arange(len(groups)) + 1
        parts = ax.violinplot(data, positions=pos, showextrema=False, showmedians=True)
        for body, g in zip(parts['bodies'], groups):
            body.set_facecolor(COLORS[g])
            body.set_alpha(0.45)
        for p, g, v in zip(pos, groups, data):
            gs = res['groups'][g][a]
            ax.plot(p, np.mean(v), 's', color='k', ms=3)
            ax.hlines([gs['mean_max_deg'], gs['mean_min_deg']], p - 0.3, p + 0.3,
                      colors=COLORS[g], lw=1.5)
        ax.set_xticks(pos)
        ax.set_xticklabels([LABELS[g] for g in groups])
        ax.set_ylabel(a + (', detrended' if a == 'yaw' else '') + ' (deg)')
        if i == 2:
            ax.set_xlabel('group (unitless)')
        ax.grid(True, axis='y')
    r = res['ratios']
    if r.get('roll_p2p') is not None:
        fig.suptitle('bars: mean max / min, square: mean\nNo FGC / FGC p-p: roll %.2fx, '
                     'pitch %.2fx, yaw %.2fx' % (r['roll_p2p'], r['pitch_p2p'], r['yaw_p2p']))
    save(fig, os.path.join(d, 'attitude_violin.png'))


if __name__ == '__main__':
    main(sys.argv[1])
