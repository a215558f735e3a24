kcs_headers = files('kcsteer.h', 'common.h', 'error.h', 'fileio.h', 'json.h', 'csv.h', 'numfmt.h', 'units.h', 'design.h', 'design_write.h', 'budget.h', 'kcdata.h',
                    'bicycle.h', 'curve.h', 'reconcile.h', 'roll.h', 'steering.h', 'steering_curves.h', 'sweep.h', 'oncentre.h', 'optim.h',
                    'sensitivity.h', 'compare.h', 'identify.h', 'tyre_mf.h',
                    'metrics.h', 'spec.h', 'target.h',
                    'explore.h', 'report.h', 'batch.h', 'traction.h', 'study.h', 'message.h', 'pool.h', 'design_splice.h', 'target_grid.h', 'target_front.h')
install_headers(kcs_headers, subdir : 'kcsteer')
