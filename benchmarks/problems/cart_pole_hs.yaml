# B1 transcribed by direct collocation, Hermite-Simpson (separated form, piecewise-constant controls).
base: cart_pole.yaml
transcription: {plugin: direct_collocation, options: {method: hermite_simpson}}
