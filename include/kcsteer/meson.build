kcs_headers = files('kcsteer.h', 'common.h', 'error.h', 'fileio.h', 'units.h', 'design.h', 'design_write.h', 'design_splice.h', 'budget.h',
                    'bicycle.h', 'curve.h', 'reconcile.h', 'roll.h', 'steering.h', 'steering_curves.h', 'sweep.h', 'oncentre.h', 'optim.h',
                    'sensitivity.h', 'compare.h',
                    'metrics.h', 'spec.h', 'target.h', 'target_grid.h',
                    'explore.h', 'report.h', 'batch.h')
install_headers(kcs_headers, subdir : 'kcsteer')
