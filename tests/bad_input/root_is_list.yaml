# expect: (root): expected a map of keys
- seed: 1
- duration_s: 1
