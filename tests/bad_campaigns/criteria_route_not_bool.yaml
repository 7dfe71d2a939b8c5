# expect: criteria.route: is the string 'yes please'; allowed: true or false
campaign: bad
mission: ../../missions/routes/square.yaml
runs: 4
seed: 1
criteria:
  route: yes please
