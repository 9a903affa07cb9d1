# Drop wall-time and timing fields from every JSON file under a folder, so runs diff byte for byte.
import json,sys,re,pathlib
DROP=re.compile(r'^(wall_s|timings|timings_s|seconds|.*_wall_s|elapsed.*|throughput.*|.*_per_s)$')
def clean(o):
    if isinstance(o,dict): return {k:clean(v) for k,v in o.items() if not DROP.match(k)}
    if isinstance(o,list): return [clean(v) for v in o]
    return o
for p in pathlib.Path(sys.argv[1]).rglob('*.json'):
    try: d=json.loads(p.read_text())
    except Exception: continue
    p.write_text(json.dumps(clean(d),indent=1))
