#!/usr/bin/python3
"""Bar chart of `fgc analyse trials`: success rate per condition with 95 % Wilson
intervals, from DIR/trials.json. Usage: analysis_trials.py DIR"""
import json
import os
import sys

import fgc_style as st


def main(d):
    with open(os.path.join(d, 'trials.json')) as f:
        res = json.load(f)
    names = res['order']
    c = [res['conditions'][n] for n in names]
    rate = [x['success_rate'] * 100 for x in c]
    lo = [max(0.0, r - x['wilson95'][0] * 100) for r, x in zip(rate, c)]
    hi = [max(0.0, x["wilson95"][1] * 100 - r) for r, x in zip(rate, c)]
    fig, axs = st.figure(1, 1, height_mm=65)
    ax = axs[0][0]
    colors = ['#d62728' if 'no' in n.lower() else '#1f77b4' for n in names]
    ax.bar(range(len(c)), rate, yerr=[lo, hi], capsize=4, color=colors, alpha=0.8)
    for i, x in enumerate(c):
        ax.text(i, x['wilson95'][1] * 100 + 2, x['text'], ha='center', va='bottom')
    ax.set_xticks(range(len(c)))
    ax.set_xticklabels([x['label'] for x in c])
    ax.set_ylim(0, 115)
    ax.set_ylabel('successful trials (%)')
    ax.set_xlabel('condition (unitless)')
    title = 'Trial success (95 % Wilson interval)'
    if res.get('fisher_exact_p') is not None:
        title += '\nFisher exact p = %.3g' % res['fisher_exact_p']
    ax.set_title(title)
    ax.grid(True, axis='y')
    st.save(fig, os.path.join(d, 'trials.png'))


if __name__ == '__main__':
    main(sys.argv[1])
