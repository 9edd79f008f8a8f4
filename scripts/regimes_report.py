"""Issue 4 figures: start, rundown, windmill and relight of gexx and cf6-class, stepped through the
same engine models the command line uses. Run: python scripts/regimes_report.py"""
import math
from plugin.engines import load_engine
from plugin.interfaces import engine_inputs, with_command
from plugin.atmosphere import flight_condition
def run(m, alt, mach, running, events, until, dt=0.02):
    fc = flight_condition(alt, mach, 0.0, m.p.inlet_recovery)
    lo,_ = m.lever_range
    inp = engine_inputs(lo, fc.p2_psia, fc.t2_degR, fc.pamb_psia, fc.v0_ft_s, fc.mach,
                        cutoff=not running)
    for te, kv in events:
        if te == 0: inp = with_command(inp, **kv)
    s, o = m.initial_state(inp, running=running)
    rows=[(0.0,o)]
    for k in range(1, int(until/dt)+1):
        t=(k-1)*dt
        for te, kv in events:
            if te>0 and te-dt/2 <= t < te+dt/2: inp = with_command(inp, **kv)
        s,o = m.step(s, inp, dt); rows.append((k*dt,o))
    return rows, fc
for name in ("gexx","cf6-class"):
    m = load_engine(name)
    rows,_ = run(m,0,0,False,[(0,dict(starter=True,ignition=True)),(10.0,dict(cutoff=False))],120)
    e10 = next(o.egt_degR for t,o in rows if t>=10)
    lo_t = next(t for t,o in rows if o.egt_degR > e10+100)-10
    cut = next(t for (t,o),(t2,o2) in zip(rows,rows[1:]) if o.starter_engaged and not o2.starter_engaged)
    nid = rows[-1][1].n2_pct
    tid = next(t for i,(t,o) in enumerate(rows) if all(abs(q.n2_pct-nid)<=0.01*nid for _,q in rows[i:]))
    pk = max(o.egt_degR for t,o in rows)
    print(f"{name}: light-off {lo_t:.1f} s after fuel; cut-out {cut:.1f} s; stable idle {tid:.1f} s after starter on (N2 {nid:.1f} %); peak start EGT {pk/1.8-273.15:.0f} C (idle {rows[-1][1].egt_degR/1.8-273.15:.0f} C, limit {m.data.start_egt_limit_degR/1.8-273.15:.0f} C)")
    rows,_ = run(m,0,0,True,[(1.0,dict(cutoff=True))],160)
    rd = next(t for t,o in rows if t>1 and o.n2_pct<5)-1
    print(f"  rundown idle -> 5 % N2: {rd:.1f} s")
    for alt,mach in ((35000,0.8),(10000,0.5),(10000,0.95)):
        rows,fc = run(m,alt,mach,True,[(0.5,dict(cutoff=True))],120)
        o=rows[-1][1]; nref=(50*mach if mach<=0.4 else 20+33*(mach-0.4))*math.sqrt(fc.t2_degR/518.67)
        print(f"  windmill {alt} ft M{mach}: N1 {o.n1_pct:.1f} % N2 {o.n2_pct:.1f} % (referred relation {nref:.1f} %, band {0.6*nref:.1f}-{1.4*nref:.1f}); thrust {o.thrust_lbf:.0f} lbf")
    for alt,mach,st in ((20000,0.75,False),(35000,0.45,False),(15000,0.45,True)):
        ev=[(0.5,dict(cutoff=True)),(60.5,dict(cutoff=False,ignition=True,starter=st))]
        rows,_ = run(m,alt,mach,True,ev,150.5)
        lit = next((t for t,o in rows if t>60.5 and o.lit), None)
        run_t = next((t for t,o in rows if t>60.5 and o.phase=="run"), None)
        print(f"  relight {alt} ft M{mach}{' starter' if st else ''}: " + (f"light-off {lit-60.5:.1f} s, idle {run_t-60.5:.1f} s after fuel" if run_t else "no relight"))
