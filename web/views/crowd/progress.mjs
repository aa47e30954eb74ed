// The crowd run's progress bar: agents done of all (and how many an edit re-adapts), the time
// taken, Cancel while it runs and Resume once it was cancelled with agents left.
import './crowd.css';

/** overlay: the element it goes in; actions: { cancel(), resume() }. Returns { update(run), setVisible(bool) }. */
export function createProgress(overlay, actions) {
  const root = document.createElement('div');
  root.id = 'crowd-progress';
  root.hidden = true;
  root.innerHTML = `
    <span class="label">crowd</span>
    <div class="track" id="crowd-bar" role="progressbar" aria-valuemin="0" aria-valuemax="100" aria-valuenow="0"><div class="fill"></div></div>
    <span class="count"></span>
    <button type="button" id="crowd-cancel" title="Stop adapting; the agents done so far stay">Cancel</button>
    <button type="button" id="crowd-resume" title="Adapt the agents that are left">Resume</button>`;
  overlay.append(root);
  const bar = root.querySelector('#crowd-bar'), fill = root.querySelector('.fill'), count = root.querySelector('.count');
  const cancel = root.querySelector('#crowd-cancel'), resume = root.querySelector('#crowd-resume');
  cancel.addEventListener('click', actions.cancel);
  resume.addEventListener('click', actions.resume);
  let visible = false;
  return {
    /** run: { total, todo (adapted in this run), done, failed, status: 'running'|'done'|'cancelled'|'failed', seconds, workers } */
    update(run) {
      root.hidden = !visible || !run;
      if (!run) return;
      const percent = run.total ? Math.floor((100 * run.done) / run.total) : 100;
      root.dataset.status = run.status;
      bar.setAttribute('aria-valuenow', String(percent));
      fill.style.width = `${percent}%`;
      const failed = run.failed ? `, ${run.failed} failed` : '';
      const when = run.status === 'running' ? `${run.workers} workers` : run.status;
      const again = run.todo < run.total ? ` (${run.todo} on the edit)` : ''; // the others kept their poses
      count.textContent = `${run.done} / ${run.total} agents${again}${failed} · ${run.seconds.toFixed(1)} s · ${when}`;
      cancel.disabled = run.status !== 'running';
      resume.hidden = !(run.status === 'cancelled' && run.done + run.failed < run.total);
    },
    setVisible(v) {
      visible = v;
      if (!v) root.hidden = true;
    },
  };
}
