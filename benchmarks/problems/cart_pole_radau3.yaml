# B1 transcribed by direct collocation, Legendre-Gauss-Radau of degree 3 (piecewise-constant controls).
base: cart_pole.yaml
transcription: {plugin: direct_collocation, options: {method: radau, degree: 3}}
