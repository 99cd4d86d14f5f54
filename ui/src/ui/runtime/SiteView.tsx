// The site beside the behavior: the simulated world's telemetry (sim/site, sim/robot) as a
// picture: walkways (blocked ones red and crossed), checkpoints with their status and reading, the
// robot where it is with its planned path, its arm and flippers; live, as the robot publishes.

import { useMemo } from 'react';
import type { Session } from '../../app/session';
import { useStore } from '../../app/store';
import { checkpointLabel, checkpointText, formatNumber, parseRobot, parseSite, picture, ROBOT_TOPIC, SITE_TOPIC, type Checkpoint, type Robot } from '../../model/site';

const STATUS_FILL: Record<string, string> = { pending: '#ffffff', measured: '#2e7d32', skipped: '#9aa3b2', failed: '#c62828' };

/** The site view, or nothing when the robot publishes no site. */
export function SiteView({ session }: { session: Session }) {
  const t = useStore(session.telemetry);
  const site = useMemo(() => parseSite(t[SITE_TOPIC]), [t]);
  const robot = useMemo(() => parseRobot(t[ROBOT_TOPIC]), [t]);
  const pic = useMemo(() => (site ? picture(site, robot) : undefined), [site, robot]);
  if (!site || !pic) return null;
  const time = robot?.time ?? site.time;
  return (
    <div className="site-view" data-testid="site-view">
      <div className="site-head">
        <b>{site.name}</b>
        {time !== undefined && (
          <span className="hint" data-testid="site-time">
            t = {time.toFixed(1)} s
          </span>
        )}
        <span style={{ flex: 1 }} />
        <RobotLine robot={robot} />
      </div>
      <svg className="site-map" viewBox={pic.viewBox.join(' ')} preserveAspectRatio="xMidYMid meet" data-testid="site-map">
        {pic.walkways.map((w) => (
          <g key={w.id} data-testid={`walkway-${w.id}`} data-blocked={w.blocked ? 'true' : 'false'} data-path={w.onPath ? 'true' : 'false'}>
            <line x1={w.x1} y1={w.y1} x2={w.x2} y2={w.y2} className={`walkway ${w.blocked ? 'blocked' : ''} ${w.onPath ? 'on-path' : ''}`} />
            {w.blocked && <Cross x={(w.x1 + w.x2) / 2} y={(w.y1 + w.y2) / 2} />}
            <title>{`walkway ${w.id}${w.blocked ? ': blocked' : ''}`}</title>
          </g>
        ))}
        {pic.path.length > 1 && <polyline className="planned-path" points={pic.path.map((p) => p.join(',')).join(' ')} data-testid="planned-path" />}
        {pic.nodes
          .filter((n) => !n.checkpoint)
          .map((n) => (
            <g key={n.id}>
              <circle cx={n.x} cy={n.y} r={4} className="site-node" />
              <text x={n.x + 6} y={n.y + 14} className="node-label">
                {n.id}
              </text>
            </g>
          ))}
        {pic.nodes
          .filter((n) => n.checkpoint)
          .map((n) => (
            <CheckpointMark key={n.id} x={n.x} y={n.y} c={n.checkpoint!} />
          ))}
        {pic.robot && robot && (
          <g
            transform={`translate(${pic.robot.x} ${pic.robot.y}) rotate(${pic.robot.heading})`}
            data-testid="robot"
            data-x={robot.x}
            data-y={robot.y}
            data-at={robot.at ?? ''}
            data-flippers={robot.flippers ? 'deployed' : 'retracted'}
          >
            {robot.flippers && <rect x={-15} y={-10} width={30} height={20} rx={4} className="flippers" />}
            <rect x={-10} y={-7} width={20} height={14} rx={3} className="robot-body" />
            <path d="M 10 -5 L 16 0 L 10 5 Z" className="robot-nose" />
          </g>
        )}
      </svg>
      <div className="site-status">
        <ArmGauge robot={robot} />
        <table className="checkpoints">
          <tbody>
            {site.checkpoints.map((c) => (
              <tr key={c.id} data-testid={`cp-row-${c.id}`} className={`cp-${c.status}`}>
                <td>
                  <b>{checkpointLabel(c.id)}</b>
                </td>
                <td className="hint">
                  {c.device}
                  {c.height !== undefined ? ` @ ${formatNumber(c.height)} m` : ''}
                </td>
                <td>
                  <span className={`cp-status ${c.status}`}>{c.status}</span>
                </td>
                <td className="mono">{c.reading !== null ? checkpointText(c) : ''}</td>
                <td className="hint">{c.machine}</td>
              </tr>
            ))}
          </tbody>
        </table>
      </div>
    </div>
  );
}

function Cross({ x, y }: { x: number; y: number }) {
  return (
    <g className="blocked-cross">
      <line x1={x - 7} y1={y - 7} x2={x + 7} y2={y + 7} />
      <line x1={x - 7} y1={y + 7} x2={x + 7} y2={y - 7} />
    </g>
  );
}

function CheckpointMark({ x, y, c }: { x: number; y: number; c: Checkpoint }) {
  const fill = STATUS_FILL[c.status] ?? '#ffffff';
  const dark = c.status === 'measured' || c.status === 'failed';
  return (
    <g data-testid={`checkpoint-${c.id}`} data-status={c.status} data-reading={c.reading ?? ''} className={`checkpoint ${c.status}`}>
      {c.device === 'lever' ? <rect x={x - 12} y={y - 12} width={24} height={24} rx={4} fill={fill} className="cp-shape" /> : <circle cx={x} cy={y} r={13} fill={fill} className="cp-shape" />}
      {c.device === 'lever' ? (
        <line x1={x - 6} y1={y + 6} x2={x + 6} y2={y - 6} className={`cp-glyph ${dark ? 'light' : ''}`} />
      ) : (
        <line x1={x} y1={y} x2={x + 7} y2={y - 6} className={`cp-glyph ${dark ? 'light' : ''}`} />
      )}
      {c.status === 'skipped' && <line x1={x - 16} y1={y + 16} x2={x + 16} y2={y - 16} className="cp-strike" />}
      <text x={x} y={y - 19} className="cp-label">
        {checkpointLabel(c.id)}
      </text>
      <text x={x} y={y + 28} className={`cp-text ${c.status}`}>
        {checkpointText(c)}
      </text>
      <title>{`${checkpointLabel(c.id)}: ${c.device}${c.height !== undefined ? ` at ${c.height} m` : ''}, ${c.status}${c.machine ? ` (${c.machine})` : ''}`}</title>
    </g>
  );
}

function RobotLine({ robot }: { robot?: Robot }) {
  if (!robot) return <span className="hint">no robot position yet</span>;
  const where = robot.at ? `at ${robot.at}` : `at (${formatNumber(robot.x)}, ${formatNumber(robot.y)})`;
  const going = robot.path.length ? ` → ${robot.path[robot.path.length - 1]}` : '';
  return (
    <span className="mono" data-testid="robot-where">
      robot {where}
      {going}
    </span>
  );
}

function ArmGauge({ robot }: { robot?: Robot }) {
  const arm = robot?.arm;
  if (!arm) return null;
  const max = Math.max(arm.max ?? arm.height, arm.height, 0.1);
  const pct = (v: number) => `${Math.min(100, Math.max(0, (v / max) * 100))}%`;
  return (
    <div className="arm" data-testid="site-arm" data-height={arm.height} data-damaged={arm.damaged ? 'true' : 'false'}>
      <div>
        arm camera <b>{arm.height.toFixed(2)} m</b>
        {arm.max !== undefined && <span className="hint"> of {arm.max.toFixed(2)} m</span>}
        {arm.damaged && (
          <span className="err" data-testid="arm-damaged">
            {' '}
            damaged{arm.limit !== null && arm.limit !== undefined ? `: lifts to ${arm.limit.toFixed(2)} m at most` : ''}
          </span>
        )}
      </div>
      <div className="bar">
        <div className={`fill ${arm.damaged ? 'damaged' : ''}`} style={{ width: pct(arm.height) }} />
        {arm.damaged && arm.limit !== null && arm.limit !== undefined && <div className="limit" style={{ left: pct(arm.limit) }} />}
      </div>
      <div data-testid="site-flippers" data-deployed={robot?.flippers ? 'true' : 'false'}>
        flippers <b>{robot?.flippers ? 'deployed' : 'retracted'}</b>
      </div>
    </div>
  );
}
