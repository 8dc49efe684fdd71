# Lab 2: the thesis' Gaussian against entropy, 3 seeds each (the seed drives the GPS-like
# positioning error and the depth noise).
#   vantage sweep lab2_sweep.yaml --out results/lab2
#   vantage report results/lab2 --html      (then open results/lab2/report/report.html)
name: lab2
base: lab2.yaml
seeds: {count: 3, start: 1}
mode: grid
axes:
  scorer.type: [gaussian, entropy]
