# expect: is a list; allowed: a mapping with keys mission, initial, legs
- mission: bad
