// What a page author might write: listen to the players' events. The log is read by the tests.
const log = document.getElementById('log');
const write = (line) => log.append(`${line}\n`);
const players = () => Array.from(document.querySelectorAll('evogait-player'));
for (const type of ['ready', 'error']) {
  // Capture on the document: the players' events do not bubble, and may fire before any listener on them exists.
  document.addEventListener(type, (e) => {
    const el = e.target;
    if (!(el instanceof Element) || el.localName !== 'evogait-player') return;
    const index = players().indexOf(el);
    el.dataset.events = `${el.dataset.events ?? ''}${type} `;
    write(`${type} #${index}${type === 'error' ? `: ${e.detail?.message}` : ''}`);
  }, true);
}
document.addEventListener('securitypolicyviolation', (e) => write(`csp: ${e.violatedDirective} ${e.blockedURI}`));
