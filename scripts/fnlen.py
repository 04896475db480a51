import re, sys, glob
rows=[]
for f in glob.glob(sys.argv[1] + '/src/**/*.rs', recursive=True):
    lines=open(f).read().split('\n')
    for i,l in enumerate(lines):
        m=re.match(r'^(\s*)(pub(\([^)]*\))?\s+)?(const\s+)?fn\s+(\w+)', l)
        if m and not l.rstrip().endswith(';'):
            ind=m.group(1)
            for j in range(i+1,len(lines)):
                if lines[j]==ind+'}':
                    rows.append((j-i+1, f.replace(sys.argv[1]+'/',''), m.group(5))); break
rows.sort(reverse=True)
for r in rows[:int(sys.argv[2])]: print(*r)
print('over 80:', sum(1 for r in rows if r[0]>80))
