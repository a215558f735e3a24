bench_budget = executable('bench-budget', 'bench_budget.c', dependencies : kcs_core_dep)
benchmark('budget', bench_budget, args : ['2000000'], timeout : 300)
