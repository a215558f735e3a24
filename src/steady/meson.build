# The steady layer: the reconciliation, the sweep, the steering curves, on-centre
# (docs/architecture.md).
kcs_steady_sources = files(
  'reconcile.c',
  'sweep.c',
  'sweep_tyres.c', 'sweep_ax.c', 'sweep_gg.c',
  'steering_curves.c',
  'oncentre.c',
)
