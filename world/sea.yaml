# The sea: its wave spectrum's shape and how it is summed, and sea states by name.
source: "Bales, S. L. (1983): Designing ships to the natural environment, Naval Engineers Journal 95(2), from the North Atlantic sea-state table of DTNSRDC/SPD-0919-01: each state's mean significant height and most probable modal period"  # where the states' figures come from
spectrum:
  significant_height_m: 0.88  # Hs: replaced by a named state's
  peak_period_s: 7.5          # Tp: replaced by a named state's
  peak_enhancement: 3.3       # JONSWAP's mean gamma (DNV-RP-C205; 1..7 seen): a growing wind sea. 1 is Pierson-Moskowitz, the fully developed sea
  direction_deg: 30.0         # mean direction the waves travel towards [deg from north]
  spreading_exponent: 10.0    # s of cos^2s(dtheta / 2): ~+-25 deg of spread, a wind sea (swell: 25 and more)
  components: 96              # summed components, one per band of equal width in log(omega)
  max_frequency_ratio: 4.0    # highest frequency / the peak's: waves down to 1/16 of the peak's length; 0.4 % of m0 above, shared out over the band
states:
  - {name: SS2, significant_height_m: 0.3, peak_period_s: 7.5}   # Hs 0.1-0.5 m; the one row not in shared/reference/sea_and_terrain.md's excerpt: from reproductions of the same table (check it against the report)
  - {name: SS3, significant_height_m: 0.88, peak_period_s: 7.5}  # Hs 0.5-1.25 m
  - {name: SS4, significant_height_m: 1.88, peak_period_s: 8.8}  # Hs 1.25-2.5 m; Tp 6.1-15.2 s; 28.7 % of the North Atlantic's time
  - {name: SS5, significant_height_m: 3.25, peak_period_s: 9.7}  # Hs 2.5-4 m
  - {name: SS6, significant_height_m: 5.0, peak_period_s: 12.4}  # Hs 4-6 m
