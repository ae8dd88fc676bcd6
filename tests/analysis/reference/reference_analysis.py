#!/usr/bin/python3
"""Independent re-implementation (numpy, no C++ code shared) of the attitude and
displacement methods of docs/analysis.md, run on the real sample logs.

Usage: /usr/bin/python3 tests/analysis/reference/reference_analysis.py [DATA_DIR] > reference.json
DATA_DIR defaults to <repo>/data/samples. The output is committed as
tests/analysis/reference/reference.json; test_analysis_real.cpp compares the C++
results against it. See README.md beside this file for provenance.
"""
import csv
import json
import os
import sys

import numpy as np

DT = 0.01            # 100 Hz grid
GYRO_THR = 10.0      # deg/s
ANGLE_THR = 12.0     # deg, |roll| or |pitch| as logged
REST_EXCLUDE = 0.5   # s before onset excluded from the rest mean
PMIN, PMAX = 6.0, 10.0
MM_PER_PX = 490.0 / 1733.0
FPS = 60.0
TRACK_PERIOD = 8.04


def tod_seconds(cell):
    hh, mm, ss = cell.strip().split(':')
    return int(hh) * 3600 + int(mm) * 60 + float(ss)


def load_witmotion(path):
    with open(path, encoding='utf-8-sig', newline='') as f:
        rows = list(csv.reader(f))
    head = [h.strip() for h in rows[0]]
    it = head.index('时间')
    ig = [head.index('角速度%s(°/s)' % a) for a in 'XYZ']
    ia = [head.index('角度%s(°)' % a) for a in 'XYZ']
    t, gy, an = [], [], []
    for r in rows[1:]:
        if not any(c.strip() for c in r):
            continue
        t.append(tod_seconds(r[it]))
        gy.append([float(r[i]) for i in ig])
        an.append([float(r[i]) for i in ia])
    t = np.array(t)
    # midnight wrap
    wraps = np.cumsum(np.r_[0, np.diff(t) < -43200.0])
    t = t + 86400.0 * wraps
    t = t - t[0]
    gy = np.array(gy)
    an = np.unwrap(np.array(an), period=360.0, axis=0)
    # keep strictly increasing stamps (a repeated stamp is dropped against the last kept one)
    kt, kg, ka = [t[0]], [gy[0]], [an[0]]
    for i in range(1, len(t)):
        if t[i] > kt[-1]:
            kt.append(t[i]); kg.append(gy[i]); ka.append(an[i])
    return np.array(kt), np.array(kg), np.array(ka)


def analyse_attitude(path, period=None):
    t, gy, an = load_witmotion(path)
    n = int(np.floor(t[-1] / DT + 1e-9)) + 1
    g = np.arange(n) * DT
    G = np.column_stack([np.interp(g, t, gy[:, i]) for i in range(3)])
    A = np.column_stack([np.interp(g, t, an[:, i]) for i in range(3)])
    mag = np.sqrt((G ** 2).sum(1))
    moving = np.where(mag > GYRO_THR)[0]
    on = moving[0]
    last = moving[-1]
    over = np.where((np.abs(A[on:, 0]) > ANGLE_THR) | (np.abs(A[on:, 1]) > ANGLE_THR))[0]
    if len(over) and on + over[0] < last:
        end, reason = on + over[0], 'attitude_limit'
    else:
        end, reason = last, 'gyro_quiet'
    t_on, t_end = g[on], g[end]
    if period is None:
        seg = A[on:end + 1]
        N = len(seg)
        k = np.arange(N)
        kmin, kmax = int(np.ceil(PMIN / DT - 1e-9)), int(np.floor(PMAX / DT + 1e-9))
        acf = np.zeros(kmax - kmin + 1)
        for ax in range(3):
            x = seg[:, ax]
            x = x - np.polyval(np.polyfit(k, x, 1), k)
            # unbiased ACF, normalised by the variance
            full = np.correlate(x, x, mode='full')[N - 1:] / (N - k) / (np.dot(x, x) / N)
            acf += full[kmin:kmax + 1] / 3.0
        j = int(np.argmax(acf))
        assert 0 < j < len(acf) - 1, 'no interior peak'
        period = (kmin + j) * DT
    rest_mask = g < t_on - REST_EXCLUDE
    rest = A[rest_mask].mean(0)
    ncyc = 0
    while t_on + (ncyc + 1) * period <= t_end:
        ncyc += 1
    an_mask = (g >= t_on) & (g < t_on + ncyc * period)
    Z = A.copy()
    Z[:, 0] -= rest[0]
    Z[:, 1] -= rest[1]
    line = np.polyfit(g[an_mask], A[an_mask, 2], 1)
    Z[:, 2] = A[:, 2] - np.polyval(line, g)
    mx, mn = [], []
    for c in range(ncyc):
        m = (g >= t_on + c * period) & (g < t_on + (c + 1) * period)
        mx.append(Z[m].max(0))
        mn.append(Z[m].min(0))
    mx, mn = np.array(mx), np.array(mn)
    return {
        'onset_s': t_on, 'end_s': t_end, 'end_reason': reason, 'period_s': period,
        'cycles': ncyc, 'rest_deg': rest.tolist(),
        'cycle_max_deg': mx.tolist(), 'cycle_min_deg': mn.tolist(),
    }


def axis_stats(mx, mn):
    out = {}
    for i, ax in enumerate(['roll', 'pitch', 'yaw']):
        a, b = float(np.mean(mx[:, i])), float(np.mean(mn[:, i]))
        out[ax] = {'mean_max_deg': a, 'mean_min_deg': b, 'mean_p2p_deg': a - b}
    return out


def analyse_track(path, fps=FPS, period=TRACK_PERIOD, s=MM_PER_PX):
    d = np.genfromtxt(path, delimiter=',', skip_header=1)
    valid = np.isfinite(d[:, 0]) & np.isfinite(d[:, 1])
    best, start, cur = (0, 0), None, 0
    for i, v in enumerate(np.r_[valid, False]):
        if v and start is None:
            start = i
        if not v and start is not None:
            if i - start > best[1] - best[0]:
                best = (start, i)
            start = None
    i0, i1 = best
    x = d[i0:i1, 0] * s
    y = -d[i0:i1, 1] * s
    t = np.arange(i1 - i0) / fps
    speed = abs(np.polyfit(t, x, 1)[0])
    ncyc = 0
    while (ncyc + 1) * period <= t[-1]:
        ncyc += 1
    m = t < ncyc * period
    yd = y[m] - np.polyval(np.polyfit(t[m], y[m], 1), t[m])
    spread = np.percentile(yd, 95) - np.percentile(yd, 5)
    return {'speed_mm_s': speed, 'vertical_spread_mm': float(spread),
            'vertical_p2p_mm': float(yd.max() - yd.min()), 'cycles': ncyc,
            'valid_frames': int(i1 - i0), 'run_start_frame': int(i0)}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    data = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, '..', '..', '..', 'data', 'samples')
    imu = {'fgc': ['XYZ_forwardNew_2.csv'], 'no_fgc': ['XYZ_no_1.csv']}
    trk = {'fgc': ['data_10xypts.csv'], 'no_fgc': ['data_03_1xypts.csv']}
    out = {'attitude': {'files': {}, 'groups': {}}, 'track': {'files': {}, 'groups': {}}}
    for grp, files in imu.items():
        pmx, pmn = [], []
        for f in files:
            r = analyse_attitude(os.path.join(data, 'imu', f))
            mx, mn = np.array(r.pop('cycle_max_deg')), np.array(r.pop('cycle_min_deg'))
            r.update(axis_stats(mx, mn))
            r['cycle_max_deg'], r['cycle_min_deg'] = mx.tolist(), mn.tolist()
            r['group'] = grp
            out['attitude']['files'][f] = r
            pmx.append(mx); pmn.append(mn)
        gs = axis_stats(np.vstack(pmx), np.vstack(pmn))
        gs['cycles'] = int(sum(len(m) for m in pmx))
        out['attitude']['groups'][grp] = gs
    G = out['attitude']['groups']
    out['attitude']['ratios'] = {
        'roll_p2p': G['no_fgc']['roll']['mean_p2p_deg'] / G['fgc']['roll']['mean_p2p_deg'],
        'pitch_p2p': G['no_fgc']['pitch']['mean_p2p_deg'] / G['fgc']['pitch']['mean_p2p_deg'],
        'yaw_p2p': G['no_fgc']['yaw']['mean_p2p_deg'] / G['fgc']['yaw']['mean_p2p_deg'],
        'roll_max': G['no_fgc']['roll']['mean_max_deg'] / G['fgc']['roll']['mean_max_deg'],
        'pitch_max': G['no_fgc']['pitch']['mean_max_deg'] / G['fgc']['pitch']['mean_max_deg'],
    }
    for grp, files in trk.items():
        for f in files:
            r = analyse_track(os.path.join(data, 'dltdv', f))
            r['group'] = grp
            out['track']['files'][f] = r
        rs = [out['track']['files'][f] for f in files]
        out['track']['groups'][grp] = {k: float(np.mean([r[k] for r in rs]))
                                       for k in ['speed_mm_s', 'vertical_spread_mm', 'vertical_p2p_mm']}
    out['provenance'] = ('tests/analysis/reference/reference_analysis.py, numpy %s, on data/samples '
                         '(copied from ../shared/data)' % np.__version__)
    json.dump(out, sys.stdout, indent=1, default=float)
    sys.stdout.write('\n')


if __name__ == '__main__':
    main()
