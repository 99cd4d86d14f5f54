// A screen that fails to draw shows why and offers to carry on, instead of leaving a blank page:
// the operator keeps the top bar (autonomy, link health) and the other screens.

import { Component, type ReactNode } from 'react';

export class ErrorBoundary extends Component<{ children: ReactNode; name: string }, { error?: Error; stack?: string }> {
  state: { error?: Error; stack?: string } = {};

  static getDerivedStateFromError(error: Error) {
    return { error };
  }

  componentDidCatch(error: Error, info: { componentStack?: string | null }) {
    console.error(`the ${this.props.name} failed: ${error.message}${info.componentStack ?? ''}`);
    this.setState({ stack: info.componentStack ?? undefined });
  }

  render() {
    if (!this.state.error) return this.props.children;
    return (
      <div className="empty" data-testid="screen-error">
        <h2>The {this.props.name} failed to draw</h2>
        <p className="err">{this.state.error.message}</p>
        <button onClick={() => this.setState({ error: undefined, stack: undefined })}>Try again</button>
        {this.state.stack && <pre style={{ textAlign: 'left', fontSize: 11, maxHeight: 300, overflow: 'auto' }}>{this.state.stack}</pre>}
      </div>
    );
  }
}
