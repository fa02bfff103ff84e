# exploration parameters for `tactex explore --params-file` (names: tactex params)
strategy: naive
naive:
  seed: 7
palm: {enabled: false}
coupling:
  k: [0.3, 0.5, 0.4, 1.0, 1.0]
